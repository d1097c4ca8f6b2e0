#include "fom/mesh/surface_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace heartemu::mesh {

namespace {

using Vec3 = std::array<double, 3>;

const char* kPalette[] = {"#d95f5f", "#5f8fd9", "#e8c15a", "#6bbf7a", "#a47fd1", "#e08d4a", "#5cc3c8", "#c9c9c9",
                          "#8c6d4f", "#d97fb8"};

struct Rgb {
  double r, g, b;
};

Rgb hex(const char* s) {
  unsigned r, g, b;
  std::sscanf(s + 1, "%02x%02x%02x", &r, &g, &b);
  return {r / 255.0, g / 255.0, b / 255.0};
}

Rgb colour_map(double t) {  // blue → light grey → red
  t = std::clamp(t, 0.0, 1.0);
  const Rgb blue{0.23, 0.30, 0.75}, grey{0.92, 0.92, 0.92}, red{0.70, 0.02, 0.15};
  const Rgb& a = t < 0.5 ? blue : grey;
  const Rgb& b = t < 0.5 ? grey : red;
  const double s = t < 0.5 ? 2.0 * t : 2.0 * t - 1.0;
  return {a.r + (b.r - a.r) * s, a.g + (b.g - a.g) * s, a.b + (b.b - a.b) * s};
}

std::string css(const Rgb& c, double shade) {
  char b[16];
  auto f = [&](double x) { return static_cast<int>(std::clamp(x * shade, 0.0, 1.0) * 255.0 + 0.5); };
  std::snprintf(b, sizeof b, "#%02x%02x%02x", f(c.r), f(c.g), f(c.b));
  return b;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

struct Face {
  std::array<std::int64_t, 3> v;
  Rgb colour;
};

std::string render(const TetMesh& m, const std::vector<Face>& faces, const PictureView& view,
                   const std::vector<std::pair<std::string, Rgb>>& legend) {
  const double az = view.azimuth_deg * M_PI / 180.0, el = view.elevation_deg * M_PI / 180.0;
  // Camera basis: d = direction towards the viewer.
  const Vec3 d = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const Vec3 right = {-std::sin(az), std::cos(az), 0.0};
  const Vec3 up = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  struct Drawn {
    double depth;
    std::array<double, 6> xy;
    std::string fill;
  };
  std::vector<Drawn> drawn;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  const Vec3 light = {d[0] + 0.3 * up[0] - 0.3 * right[0], d[1] + 0.3 * up[1] - 0.3 * right[1],
                      d[2] + 0.3 * up[2] - 0.3 * right[2]};
  const double light_norm = std::sqrt(dot(light, light));
  const bool clip = dot(view.clip_normal, view.clip_normal) > 0.0;
  for (const auto& f : faces) {
    const Vec3 a = m.vertex(f.v[0]), b = m.vertex(f.v[1]), c = m.vertex(f.v[2]);
    const Vec3 centroid = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
    if (clip && dot(view.clip_normal, centroid) > view.clip_offset) continue;
    const Vec3 u = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    Vec3 n = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double nn = std::sqrt(dot(n, n));
    if (nn == 0.0) continue;
    const double lambert = std::abs(dot(n, light)) / (nn * light_norm);  // two-sided
    Drawn t;
    t.depth = dot(centroid, d);
    const Vec3* p[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      t.xy[2 * k] = dot(*p[k], right);
      t.xy[2 * k + 1] = -dot(*p[k], up);
      xmin = std::min(xmin, t.xy[2 * k]);
      xmax = std::max(xmax, t.xy[2 * k]);
      ymin = std::min(ymin, t.xy[2 * k + 1]);
      ymax = std::max(ymax, t.xy[2 * k + 1]);
    }
    t.fill = css(f.colour, 0.35 + 0.65 * lambert);
    drawn.push_back(std::move(t));
  }
  std::sort(drawn.begin(), drawn.end(), [](const Drawn& x, const Drawn& y) { return x.depth < y.depth; });
  const double legend_width = legend.empty() ? 0.0 : 120.0;
  const double top = view.title.empty() ? 10.0 : 30.0;
  const double W = view.width - legend_width - 20.0, H = view.height - top - 10.0;
  const double scale = std::min(W / std::max(xmax - xmin, 1e-30), H / std::max(ymax - ymin, 1e-30));
  const double ox = 10.0 + 0.5 * (W - scale * (xmax - xmin)), oy = top + 0.5 * (H - scale * (ymax - ymin));
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << view.width << "\" height=\"" << view.height
    << "\" viewBox=\"0 0 " << view.width << ' ' << view.height << "\" font-family=\"sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!view.title.empty())
    o << "<text x=\"10\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" << xml_escape(view.title) << "</text>\n";
  o.setf(std::ios::fixed);
  o.precision(1);
  const char* stroke = view.edges ? "#333333" : "none";
  for (const auto& t : drawn) {
    o << "<polygon points=\"";
    for (int k = 0; k < 3; ++k)
      o << ox + scale * (t.xy[2 * k] - xmin) << ',' << oy + scale * (t.xy[2 * k + 1] - ymin) << (k < 2 ? " " : "");
    o << "\" fill=\"" << t.fill << "\" stroke=\"" << (view.edges ? stroke : t.fill)
      << "\" stroke-width=\"0.2\" stroke-opacity=\"" << (view.edges ? "0.5" : "1") << "\"/>\n";
  }
  double ly = top + 10.0;
  for (const auto& [name, colour] : legend) {
    o << "<rect x=\"" << view.width - legend_width << "\" y=\"" << ly << "\" width=\"14\" height=\"14\" fill=\""
      << css(colour, 1.0) << "\" stroke=\"#333\"/>\n<text x=\"" << view.width - legend_width + 20 << "\" y=\""
      << ly + 12 << "\" font-size=\"12\">" << xml_escape(name) << "</text>\n";
    ly += 20.0;
  }
  o << "</svg>\n";
  return o.str();
}

std::vector<std::array<std::int64_t, 3>> picture_faces(const TetMesh& m) {
  std::vector<std::array<std::int64_t, 3>> faces;
  for (const auto& f : exterior_faces(m)) faces.push_back({f[0], f[1], f[2]});
  return faces;
}

}  // namespace

std::string surface_svg(const TetMesh& m, const PictureView& view) {
  std::vector<Face> faces;
  std::vector<std::pair<std::string, Rgb>> legend;
  std::map<int, Rgb> colour;
  int k = 0;
  for (const auto& [tag, name] : m.boundaries) {
    colour[tag] = hex(kPalette[k++ % 10]);
    legend.emplace_back(name, colour[tag]);
  }
  for (std::size_t f = 0; f < m.n_triangles(); ++f)
    faces.push_back({{m.triangles[3 * f], m.triangles[3 * f + 1], m.triangles[3 * f + 2]}, colour[m.triangle_tag[f]]});
  if (faces.empty())
    for (const auto& f : picture_faces(m)) faces.push_back({f, hex(kPalette[7])});
  return render(m, faces, view, legend);
}

std::string scalar_svg(const TetMesh& m, const std::vector<double>& values, const std::string& label,
                       const PictureView& view) {
  std::vector<std::array<std::int64_t, 3>> tri;
  for (std::size_t f = 0; f < m.n_triangles(); ++f)
    tri.push_back({m.triangles[3 * f], m.triangles[3 * f + 1], m.triangles[3 * f + 2]});
  if (tri.empty()) tri = picture_faces(m);
  double a = std::numeric_limits<double>::infinity(), hi = -a;
  for (double v : values)
    if (std::isfinite(v)) {
      a = std::min(a, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(a)) a = hi = 0.0;
  const double b = std::max(hi, a + 1e-300);
  const Rgb none = hex(kNoValueColour);
  bool any_none = false;
  std::vector<Face> faces;
  for (const auto& t : tri) {
    const double v = (values[t[0]] + values[t[1]] + values[t[2]]) / 3.0;
    const bool has_value = std::isfinite(v);
    any_none = any_none || !has_value;
    faces.push_back({t, has_value ? colour_map((v - a) / (b - a)) : none});
  }
  char lo_text[64], hi_text[64];
  std::snprintf(lo_text, sizeof lo_text, "%s = %.3g", label.c_str(), a);
  std::snprintf(hi_text, sizeof hi_text, "%s = %.3g", label.c_str(), b);
  std::vector<std::pair<std::string, Rgb>> legend = {{lo_text, colour_map(0.0)}, {hi_text, colour_map(1.0)}};
  if (any_none) legend.emplace_back(view.no_value_label, none);
  return render(m, faces, view, legend);
}

std::string combine_svgs(const std::vector<std::string>& pictures, int width, int height) {
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width * pictures.size() << "\" height=\"" << height
    << "\">\n";
  for (std::size_t i = 0; i < pictures.size(); ++i) {
    std::string inner = pictures[i];
    const auto pos = inner.find("<svg ");
    inner.insert(pos + 5, "x=\"" + std::to_string(width * i) + "\" y=\"0\" ");
    o << inner;
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace heartemu::mesh
