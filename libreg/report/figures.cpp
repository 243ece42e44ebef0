#include "report/figures.h"

#include <itkBinaryContourImageFilter.h>
#include <itkIdentityTransform.h>
#include <itkImageFileWriter.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkNearestNeighborInterpolateImageFunction.h>
#include <itkPNGImageIO.h>
#include <itkRGBPixel.h>
#include <itkResampleImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/memory_file.h"
#include "image/itk_bridge.h"

namespace brainshift {
namespace {

// Section frame: pixel (c, r) ↦ centre + (c − halfW)·h·u + (r − halfH)·h·v.
struct Frame {
  Eigen::Vector3d centre, u, v, n;
  double h = 1;
  int width = 0, height = 0, halfW = 0, halfH = 0;
};

Frame frameOf(const Eigen::Vector3d& centre, SectionPlane plane, const SectionOptions& o) {
  if (!(o.pixelMm > 0) || !(o.widthMm > 0) || !(o.heightMm > 0))
    throw InputError("section options: pixelMm, widthMm and heightMm must be positive");
  Frame f;
  f.centre = centre;
  f.h = o.pixelMm;
  f.u = Eigen::Vector3d::UnitX();  // +L to the image right: radiological convention
  f.v = plane == SectionPlane::Axial ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  f.n = f.u.cross(f.v);
  if (o.viewCentre) {  // slide the field of view within the plane; the plane stays through `centre`
    const Eigen::Vector3d d = *o.viewCentre - centre;
    f.centre = centre + d.dot(f.u) * f.u + d.dot(f.v) * f.v;
  }
  f.halfW = static_cast<int>(std::lround(o.widthMm / (2 * o.pixelMm)));
  f.halfH = static_cast<int>(std::lround(o.heightMm / (2 * o.pixelMm)));
  f.width = 2 * f.halfW + 1;
  f.height = 2 * f.halfH + 1;
  return f;
}

// Samples `img` on the section (a W×H×1 grid with direction (u, v, n)) through ITK's
// resampler; returns the W×H values, column fastest.
template <class T, class Interpolator>
std::vector<T> sample(const Image<T>& img, const Frame& f, T outside) {
  using ItkImage = itk::Image<T, 3>;
  auto input = detail::toItk(img);
  auto resample = itk::ResampleImageFilter<ItkImage, ItkImage>::New();
  resample->SetInput(input);
  resample->SetTransform(itk::IdentityTransform<double, 3>::New());
  resample->SetInterpolator(Interpolator::New());
  typename ItkImage::SizeType size{{static_cast<itk::SizeValueType>(f.width),
                                    static_cast<itk::SizeValueType>(f.height), 1}};
  typename ItkImage::SpacingType spacing;
  spacing[0] = spacing[1] = f.h;
  spacing[2] = 1;
  typename ItkImage::PointType origin;
  const Eigen::Vector3d o = f.centre - f.halfW * f.h * f.u - f.halfH * f.h * f.v;
  typename ItkImage::DirectionType dir;
  for (int a = 0; a < 3; ++a) {
    origin[a] = o[a];
    dir(a, 0) = f.u[a];
    dir(a, 1) = f.v[a];
    dir(a, 2) = f.n[a];
  }
  resample->SetSize(size);
  resample->SetOutputSpacing(spacing);
  resample->SetOutputOrigin(origin);
  resample->SetOutputDirection(dir);
  resample->SetDefaultPixelValue(outside);
  resample->Update();
  const T* buf = resample->GetOutput()->GetBufferPointer();
  return std::vector<T>(buf, buf + static_cast<std::size_t>(f.width) * f.height);
}

using RgbPixel = itk::RGBPixel<unsigned char>;
using Canvas = itk::Image<RgbPixel, 2>;

Canvas::Pointer makeCanvas(int width, int height) {
  auto c = Canvas::New();
  Canvas::RegionType region;
  region.SetSize(0, static_cast<itk::SizeValueType>(width));
  region.SetSize(1, static_cast<itk::SizeValueType>(height));
  c->SetRegions(region);
  c->Allocate();
  RgbPixel black;
  black.Fill(0);
  c->FillBuffer(black);
  return c;
}

void put(Canvas* c, int x, int y, const Rgb& rgb) {
  const auto size = c->GetLargestPossibleRegion().GetSize();
  if (x < 0 || y < 0 || x >= static_cast<int>(size[0]) || y >= static_cast<int>(size[1])) return;
  RgbPixel p;
  for (int a = 0; a < 3; ++a) p[a] = rgb[a];
  c->SetPixel({{x, y}}, p);
}

// Outlines each layer: label pixels with a face neighbour outside the label
// (itk::BinaryContourImageFilter on the nearest-neighbour section of the labelmap).
void drawContours(Canvas* canvas, const std::vector<ContourLayer>& layers, const Frame& f, int pixels) {
  using Mask = itk::Image<unsigned char, 2>;
  for (const auto& layer : layers) {
    if (!layer.labels) continue;
    using NN = itk::NearestNeighborInterpolateImageFunction<itk::Image<Label, 3>, double>;
    const auto labels = sample<Label, NN>(*layer.labels, f, Label{0});
    auto mask = Mask::New();
    Mask::RegionType region;
    region.SetSize(0, static_cast<itk::SizeValueType>(f.width));
    region.SetSize(1, static_cast<itk::SizeValueType>(f.height));
    mask->SetRegions(region);
    mask->Allocate();
    for (std::size_t n = 0; n < labels.size(); ++n) mask->GetBufferPointer()[n] = labels[n] == layer.label;
    auto contour = itk::BinaryContourImageFilter<Mask, Mask>::New();
    contour->SetInput(mask);
    contour->SetForegroundValue(1);
    contour->SetBackgroundValue(0);
    contour->SetFullyConnected(false);
    contour->Update();
    const unsigned char* edge = contour->GetOutput()->GetBufferPointer();
    for (int r = 0; r < f.height; ++r)
      for (int c = 0; c < f.width; ++c)
        if (edge[static_cast<std::size_t>(r) * f.width + c])
          for (int dy = 0; dy < pixels; ++dy)
            for (int dx = 0; dx < pixels; ++dx)
              if (c + dx < f.width && r + dy < f.height) put(canvas, c + dx, r + dy, layer.colour);
  }
}

void drawScaleBar(Canvas* canvas, const Frame& f, double mm, int thickness) {
  const int len = static_cast<int>(std::lround(mm / f.h));
  if (len <= 0 || len > f.width - 8) return;
  for (int t = 0; t < thickness; ++t)
    for (int x = 0; x < len; ++x) put(canvas, 5 + x, f.height - 6 - t, {255, 255, 255});
}

// 5-row bitmap glyphs for the colour-bar labels.
const std::map<char, std::vector<const char*>>& glyphs() {
  static const std::map<char, std::vector<const char*>> g = {
      {'0', {"111", "101", "101", "101", "111"}}, {'1', {"010", "110", "010", "010", "111"}},
      {'2', {"111", "001", "111", "100", "111"}}, {'3', {"111", "001", "111", "001", "111"}},
      {'4', {"101", "101", "111", "001", "001"}}, {'5', {"111", "100", "111", "001", "111"}},
      {'6', {"111", "100", "111", "101", "111"}}, {'7', {"111", "001", "001", "001", "001"}},
      {'8', {"111", "101", "111", "101", "111"}}, {'9', {"111", "101", "111", "001", "111"}},
      {'.', {"0", "0", "0", "0", "1"}},           {'-', {"000", "000", "111", "000", "000"}},
      {'m', {"00000", "00000", "11110", "10101", "10101"}}, {' ', {"0", "0", "0", "0", "0"}},
      {'A', {"010", "101", "111", "101", "101"}}, {'B', {"110", "101", "110", "101", "110"}},
      {'C', {"011", "100", "100", "100", "011"}}, {'D', {"110", "101", "101", "101", "110"}},
      {'E', {"111", "100", "110", "100", "111"}}, {'F', {"111", "100", "110", "100", "100"}},
      {'G', {"011", "100", "101", "101", "011"}}, {'H', {"101", "101", "111", "101", "101"}},
      {'I', {"111", "010", "010", "010", "111"}}, {'J', {"001", "001", "001", "101", "010"}},
      {'K', {"101", "101", "110", "101", "101"}}, {'L', {"100", "100", "100", "100", "111"}},
      {'M', {"101", "111", "111", "101", "101"}}, {'N', {"110", "101", "101", "101", "101"}},
      {'O', {"010", "101", "101", "101", "010"}}, {'P', {"110", "101", "110", "100", "100"}},
      {'Q', {"010", "101", "101", "110", "011"}}, {'R', {"110", "101", "110", "101", "101"}},
      {'S', {"011", "100", "010", "001", "110"}}, {'T', {"111", "010", "010", "010", "010"}},
      {'U', {"101", "101", "101", "101", "111"}}, {'V', {"101", "101", "101", "101", "010"}},
      {'W', {"101", "101", "111", "111", "101"}}, {'X', {"101", "101", "010", "101", "101"}},
      {'Y', {"101", "101", "010", "010", "010"}}, {'Z', {"111", "001", "010", "100", "111"}},
      {':', {"0", "1", "0", "1", "0"}},           {';', {"0", "1", "0", "1", "1"}},
      {',', {"0", "0", "0", "1", "1"}},           {'|', {"1", "1", "1", "1", "1"}},
      {'(', {"01", "10", "10", "10", "01"}},      {')', {"10", "01", "01", "01", "10"}},
      {'/', {"001", "001", "010", "100", "100"}}, {'=', {"000", "111", "000", "111", "000"}},
      {'+', {"000", "010", "111", "010", "000"}}};
  return g;
}

constexpr int kGlyphScale = 2;

// Glyph rows of a character; a character without a glyph is drawn as a space.
const std::vector<const char*>& glyph(char ch) {
  const auto it = glyphs().find(ch);
  return it != glyphs().end() ? it->second : glyphs().at(' ');
}

int textWidth(const std::string& s, int scale = kGlyphScale) {
  int w = 0;
  for (char ch : s) w += (static_cast<int>(std::string(glyph(ch)[0]).size()) + 1) * scale;
  return w;
}

void drawText(Canvas* canvas, int x, int y, const std::string& s, const Rgb& rgb, int scale = kGlyphScale) {
  for (char ch : s) {
    const auto& rows = glyph(ch);
    const int w = static_cast<int>(std::string(rows[0]).size());
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < w; ++c)
        if (rows[r][c] == '1')
          for (int dy = 0; dy < scale; ++dy)
            for (int dx = 0; dx < scale; ++dx) put(canvas, x + c * scale + dx, y + r * scale + dy, rgb);
    x += (w + 1) * scale;
  }
}

// Text over the image: black halo one glyph pixel wide, then the text.
void drawHaloText(Canvas* canvas, int x, int y, const std::string& s, const Rgb& rgb, int scale) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx || dy) drawText(canvas, x + dx * scale, y + dy * scale, s, {0, 0, 0}, scale);
  drawText(canvas, x, y, s, rgb, scale);
}

// Height of the annotation lines below the section (0 without annotations).
int stripHeight(const FigureAnnotations& a) {
  if (!a.enabled) return 0;
  const int lines = (a.title.empty() ? 0 : 1) + (a.legend.empty() ? 0 : 1);
  return lines == 0 ? 0 : 4 + lines * 8 * a.scale;
}

// The title and legend lines below the section (rows from `top`), the orientation letters at
// the section's edges (columns +L: R left, L right; rows A/P (axial) or S/I (coronal)), and the
// scale bar's length above it.
void drawAnnotations(Canvas* canvas, const FigureAnnotations& a, SectionPlane plane, int sectionWidth, int top,
                     double scaleBarMm, const Frame& f) {
  if (!a.enabled) return;
  const int k = a.scale, glyphH = 5 * k;
  int y = top + 4;
  if (!a.title.empty()) {
    drawText(canvas, 4, y, a.title, {255, 255, 255}, k);
    y += 8 * k;
  }
  int x = 4;
  for (const auto& e : a.legend) {
    for (int dy = 0; dy < glyphH; ++dy)
      for (int dx = 0; dx < glyphH; ++dx) put(canvas, x + dx, y + dy, e.colour);
    x += glyphH + 2 * k;
    drawText(canvas, x, y, e.text, {255, 255, 255}, k);
    x += textWidth(e.text, k) + 4 * k;
  }
  const int len = static_cast<int>(std::lround(scaleBarMm / f.h));
  if (scaleBarMm > 0 && len > 0 && len <= f.width - 8) {
    char text[32];
    std::snprintf(text, sizeof text, "%g mm", scaleBarMm);
    drawHaloText(canvas, 5, f.height - 8 - glyphH - 2 * k, text, {255, 255, 255}, k);
  }
  if (a.orientation) {
    const int midY = f.height / 2 - glyphH / 2, midX = sectionWidth / 2 - textWidth("A", k) / 2;
    drawHaloText(canvas, 2 * k, midY, "R", {255, 255, 255}, k);
    drawHaloText(canvas, sectionWidth - textWidth("L", k) - k, midY, "L", {255, 255, 255}, k);
    drawHaloText(canvas, midX, 2 * k, plane == SectionPlane::Axial ? "A" : "S", {255, 255, 255}, k);
    drawHaloText(canvas, midX, f.height - glyphH - 2 * k, plane == SectionPlane::Axial ? "P" : "I", {255, 255, 255}, k);
  }
}

// Viridis-like map through five of its anchor colours, t ∈ [0, 1].
Rgb colourMap(double t) {
  static const double anchors[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double s = t - i;
  Rgb out;
  for (int a = 0; a < 3; ++a)
    out[a] = static_cast<unsigned char>(std::lround((1 - s) * anchors[i][a] + s * anchors[i + 1][a]));
  return out;
}

// Through memory (core/memory_file.h): ITK's PNG writer frees a buffer twice when a write
// fails on a full disk.
void writePng(const Canvas* canvas, const std::filesystem::path& png) {
  const std::string bytes = writeInMemory(png, [&](const std::string& name) {
    auto writer = itk::ImageFileWriter<Canvas>::New();
    writer->SetImageIO(itk::PNGImageIO::New());
    writer->SetInput(canvas);
    writer->SetFileName(name);
    try {
      writer->Update();
    } catch (const itk::ExceptionObject& e) {
      throw OutputError("cannot write figure " + png.string() + ": " + detail::itkReason(e));
    }
  });
  writeBytesAtomically(png, bytes);
}

double percentile(std::vector<float> v, double q) {
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

Eigen::Vector2i sectionPixel(const Eigen::Vector3d& centre, SectionPlane plane, const SectionOptions& options,
                             const Eigen::Vector3d& point) {
  const Frame f = frameOf(centre, plane, options);
  const Eigen::Vector3d d = point - f.centre;
  return {static_cast<int>(std::lround(d.dot(f.u) / f.h)) + f.halfW,
          static_cast<int>(std::lround(d.dot(f.v) / f.h)) + f.halfH};
}

FigureInfo writeSectionFigure(const ScalarImage& t1, const std::vector<ContourLayer>& contours,
                              const Eigen::Vector3d& centre, SectionPlane plane, const std::filesystem::path& png,
                              const SectionOptions& options) {
  const Frame f = frameOf(centre, plane, options);
  using Linear = itk::LinearInterpolateImageFunction<itk::Image<float, 3>, double>;
  const auto grey = sample<float, Linear>(t1, f, 0.0f);
  FigureInfo info;
  info.width = info.sectionWidth = f.width;
  info.sectionHeight = f.height;
  info.height = f.height + stripHeight(options.annotations);
  std::vector<float> nonzero;
  for (float g : grey)
    if (g != 0) nonzero.push_back(g);
  if (nonzero.empty()) nonzero.push_back(0);
  info.windowLow = std::isnan(options.windowLow) ? percentile(nonzero, 0.01) : options.windowLow;
  info.windowHigh = std::isnan(options.windowHigh) ? percentile(nonzero, 0.99) : options.windowHigh;
  const double span = info.windowHigh > info.windowLow ? info.windowHigh - info.windowLow : 1.0;
  auto canvas = makeCanvas(info.width, info.height);
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c) {
      const double t = std::clamp((grey[static_cast<std::size_t>(r) * f.width + c] - info.windowLow) / span, 0.0, 1.0);
      const auto g = static_cast<unsigned char>(std::lround(255 * t));
      put(canvas, c, r, {g, g, g});
    }
  drawContours(canvas, contours, f, options.contourPixels);
  drawScaleBar(canvas, f, options.scaleBarMm, 2 * options.contourPixels);
  drawAnnotations(canvas, options.annotations, plane, f.width, f.height, options.scaleBarMm, f);
  writePng(canvas, png);
  return info;
}

FigureInfo writeDisplacementFigure(const DisplacementImage& field, const std::vector<ContourLayer>& contours,
                                   const Eigen::Vector3d& centre, SectionPlane plane,
                                   const std::filesystem::path& png, const SectionOptions& options) {
  const Frame f = frameOf(centre, plane, options);
  ScalarImage magnitude;
  magnitude.geometry = field.geometry;
  magnitude.data.resize(field.data.size());
  std::transform(field.data.begin(), field.data.end(), magnitude.data.begin(),
                 [](const Eigen::Vector3f& d) { return d.norm(); });
  using Linear = itk::LinearInterpolateImageFunction<itk::Image<float, 3>, double>;
  const auto mag = sample<float, Linear>(magnitude, f, 0.0f);

  FigureInfo info;
  info.sectionWidth = f.width;
  info.sectionHeight = f.height;
  info.height = f.height + stripHeight(options.annotations);
  info.windowLow = std::isnan(options.windowLow) ? 0.0 : options.windowLow;
  info.windowHigh = std::isnan(options.windowHigh) ? *std::max_element(mag.begin(), mag.end()) : options.windowHigh;
  const double span = info.windowHigh > info.windowLow ? info.windowHigh - info.windowLow : 1.0;

  // Colour bar to the right: gap, bar, gap, labels.
  const std::string high = label(info.windowHigh) + " mm", low = label(info.windowLow);
  const int gap = 8, barWidth = 16, margin = 10;
  const int barX = f.width + gap;
  info.width = barX + barWidth + 4 + std::max(textWidth(high), textWidth(low)) + 4;
  if (options.annotations.enabled)  // the title and legend below need the width
    info.width = std::max(info.width, textWidth(options.annotations.title, options.annotations.scale) + 8);
  auto canvas = makeCanvas(info.width, info.height);
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c)
      put(canvas, c, r, colourMap((mag[static_cast<std::size_t>(r) * f.width + c] - info.windowLow) / span));
  const int top = margin, bottom = f.height - 1 - margin;
  for (int r = top; r <= bottom; ++r) {
    const Rgb rgb = colourMap(static_cast<double>(bottom - r) / std::max(1, bottom - top));
    for (int c = 0; c < barWidth; ++c) put(canvas, barX + c, r, rgb);
  }
  drawText(canvas, barX + barWidth + 4, top, high, {255, 255, 255});
  drawText(canvas, barX + barWidth + 4, bottom - 5 * kGlyphScale + 1, low, {255, 255, 255});
  drawContours(canvas, contours, f, options.contourPixels);
  drawScaleBar(canvas, f, options.scaleBarMm, 2 * options.contourPixels);
  drawAnnotations(canvas, options.annotations, plane, f.width, f.height, options.scaleBarMm, f);
  writePng(canvas, png);
  return info;
}

}  // namespace brainshift
