// Checks a screenshot of the viewer's headless mode:
//   viewer_png_check --distinct N A.png       at least N distinct colours (not blank)
//   viewer_png_check --magenta N A.png        at least N pure magenta pixels (the highlight)
//   viewer_png_check --more-edges A.png B.png B has at least 10% more mesh-edge pixels (0,0,51) than A
//   viewer_png_check --no-magenta A.png       no pure magenta pixel (no highlight)
//   viewer_png_check --edges N A.png          at least N mesh-edge pixels (0,0,51)
//   viewer_png_check --shaded N A.png         in the view (right of x = 360, above the 60 bottom rows:
//                                             not the panels), at least N pixels of a shaded surface
//                                             (coloured: not grey, not the edge colour, not magenta)
//                                             in at least 32 distinct colours (shading varies them)
//   viewer_png_check --differ N A.png B.png   at least N pixels differ between A and B (same size)
//   viewer_png_check --near R,G,B N A.png     at least N pixels within 2 of (R, G, B) in each channel
//                                             (a colour of the colour map, drawn flat and unlit)
//   viewer_png_check --near-box X0,Y0,X1,Y1 R,G,B N A.png
//                                             the same within the box [X0, X1) x [Y0, Y1) (pixels, y
//                                             down; a negative X counts from the right edge, a negative
//                                             Y from the bottom): a legend's swatch in its corner
//   viewer_png_check --hue R,G,B N A.png [X0,Y0,X1,Y1]
//                                             at least N pixels (in the box, default the whole image)
//                                             that are (R, G, B) shaded: s (R, G, B) within 6 in each
//                                             channel for some brightness s in [0.3, 1.05] (a tag's
//                                             colour on the lit 3D surface)
#include <stb_image.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

namespace {

struct Image {
  int w = 0, h = 0;
  unsigned char* p = nullptr;
  ~Image() {
    if (p) stbi_image_free(p);
  }
};

bool load(const char* path, Image& img) {
  int n = 0;
  img.p = stbi_load(path, &img.w, &img.h, &n, 3);
  if (!img.p) std::fprintf(stderr, "cannot read %s\n", path);
  return img.p != nullptr;
}

long count(const Image& img, int r, int g, int b) {
  long n = 0;
  for (long i = 0; i < static_cast<long>(img.w) * img.h; ++i)
    if (img.p[3 * i] == r && img.p[3 * i + 1] == g && img.p[3 * i + 2] == b) ++n;
  return n;
}

// "X0,Y0,X1,Y1" with negative values from the right / bottom edge.
bool parse_box(const char* text, const Image& img, int box[4]) {
  char extra = 0;
  if (std::sscanf(text, "%d,%d,%d,%d%c", &box[0], &box[1], &box[2], &box[3], &extra) != 4) return false;
  for (int k = 0; k < 4; ++k)
    if (box[k] < 0) box[k] += (k % 2 == 0 ? img.w : img.h) + 1;
  box[0] = std::max(0, box[0]);
  box[1] = std::max(0, box[1]);
  box[2] = std::min(img.w, box[2]);
  box[3] = std::min(img.h, box[3]);
  return true;
}

bool parse_rgb(const char* text, int& r, int& g, int& b) {
  char extra = 0;
  return std::sscanf(text, "%d,%d,%d%c", &r, &g, &b, &extra) == 3;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--distinct") == 0) {
    Image img;
    if (!load(argv[3], img)) return 1;
    std::set<long> colours;
    for (long i = 0; i < static_cast<long>(img.w) * img.h; ++i) colours.insert((img.p[3 * i] << 16) | (img.p[3 * i + 1] << 8) | img.p[3 * i + 2]);
    std::printf("%s: %dx%d, %zu distinct colours\n", argv[3], img.w, img.h, colours.size());
    return static_cast<long>(colours.size()) >= std::atol(argv[2]) ? 0 : 1;
  }
  if (argc == 4 && std::strcmp(argv[1], "--magenta") == 0) {
    Image img;
    if (!load(argv[3], img)) return 1;
    const long n = count(img, 255, 0, 255);
    std::printf("%s: %ld magenta pixels\n", argv[3], n);
    return n >= std::atol(argv[2]) ? 0 : 1;
  }
  if (argc == 4 && std::strcmp(argv[1], "--more-edges") == 0) {
    Image a, b;
    if (!load(argv[2], a) || !load(argv[3], b)) return 1;
    const long na = count(a, 0, 0, 51), nb = count(b, 0, 0, 51);
    std::printf("edge pixels: %ld in %s, %ld in %s\n", na, argv[2], nb, argv[3]);
    return na > 0 && nb * 10 >= na * 11 ? 0 : 1;
  }
  if (argc == 3 && std::strcmp(argv[1], "--no-magenta") == 0) {
    Image img;
    if (!load(argv[2], img)) return 1;
    const long n = count(img, 255, 0, 255);
    std::printf("%s: %ld magenta pixels\n", argv[2], n);
    return n == 0 ? 0 : 1;
  }
  if (argc == 4 && std::strcmp(argv[1], "--edges") == 0) {
    Image img;
    if (!load(argv[3], img)) return 1;
    const long n = count(img, 0, 0, 51);
    std::printf("%s: %ld edge pixels\n", argv[3], n);
    return n >= std::atol(argv[2]) ? 0 : 1;
  }
  if (argc == 4 && std::strcmp(argv[1], "--shaded") == 0) {
    Image img;
    if (!load(argv[3], img)) return 1;
    long n = 0;
    std::set<long> colours;
    for (int y = 0; y < img.h - 60; ++y)
      for (int x = 360; x < img.w; ++x) {
        const unsigned char* p = img.p + 3 * (static_cast<long>(y) * img.w + x);
        const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
        if (hi - lo <= 8) continue;                                // grey: background, panels
        if (p[0] == 0 && p[1] == 0 && p[2] == 51) continue;         // edges
        if (p[0] == 255 && p[1] == 0 && p[2] == 255) continue;      // the highlight
        ++n;
        colours.insert((p[0] << 16) | (p[1] << 8) | p[2]);
      }
    std::printf("%s: %ld shaded pixels in %zu colours\n", argv[3], n, colours.size());
    return n >= std::atol(argv[2]) && colours.size() >= 32 ? 0 : 1;
  }
  if (argc == 5 && std::strcmp(argv[1], "--differ") == 0) {
    Image a, b;
    if (!load(argv[3], a) || !load(argv[4], b)) return 1;
    if (a.w != b.w || a.h != b.h) {
      std::fprintf(stderr, "sizes differ\n");
      return 1;
    }
    long n = 0;
    for (long i = 0; i < static_cast<long>(a.w) * a.h; ++i)
      if (a.p[3 * i] != b.p[3 * i] || a.p[3 * i + 1] != b.p[3 * i + 1] || a.p[3 * i + 2] != b.p[3 * i + 2]) ++n;
    std::printf("%ld pixels differ between %s and %s\n", n, argv[3], argv[4]);
    return n >= std::atol(argv[2]) ? 0 : 1;
  }
  if (argc == 5 && std::strcmp(argv[1], "--near") == 0) {
    int r = 0, g = 0, b = 0;
    char extra = 0;
    if (std::sscanf(argv[2], "%d,%d,%d%c", &r, &g, &b, &extra) != 3) {
      std::fprintf(stderr, "--near needs R,G,B\n");
      return 2;
    }
    Image img;
    if (!load(argv[4], img)) return 1;
    long n = 0;
    for (long i = 0; i < static_cast<long>(img.w) * img.h; ++i)
      if (std::abs(img.p[3 * i] - r) <= 2 && std::abs(img.p[3 * i + 1] - g) <= 2 && std::abs(img.p[3 * i + 2] - b) <= 2) ++n;
    std::printf("%s: %ld pixels near (%d, %d, %d)\n", argv[4], n, r, g, b);
    return n >= std::atol(argv[3]) ? 0 : 1;
  }
  if (argc == 6 && std::strcmp(argv[1], "--near-box") == 0) {
    int r = 0, g = 0, b = 0, box[4];
    Image img;
    if (!load(argv[5], img)) return 1;
    if (!parse_box(argv[2], img, box) || !parse_rgb(argv[3], r, g, b)) {
      std::fprintf(stderr, "--near-box needs X0,Y0,X1,Y1 R,G,B N FILE\n");
      return 2;
    }
    long n = 0;
    for (int y = box[1]; y < box[3]; ++y)
      for (int x = box[0]; x < box[2]; ++x) {
        const unsigned char* p = img.p + 3 * (static_cast<long>(y) * img.w + x);
        if (std::abs(p[0] - r) <= 2 && std::abs(p[1] - g) <= 2 && std::abs(p[2] - b) <= 2) ++n;
      }
    std::printf("%s: %ld pixels near (%d, %d, %d) in [%d, %d) x [%d, %d)\n", argv[5], n, r, g, b, box[0], box[2], box[1], box[3]);
    return n >= std::atol(argv[4]) ? 0 : 1;
  }
  if ((argc == 5 || argc == 6) && std::strcmp(argv[1], "--hue") == 0) {
    int r = 0, g = 0, b = 0;
    Image img;
    if (!load(argv[4], img)) return 1;
    int box[4] = {0, 0, img.w, img.h};
    if (!parse_rgb(argv[2], r, g, b) || (argc == 6 && !parse_box(argv[5], img, box))) {
      std::fprintf(stderr, "--hue needs R,G,B N FILE [X0,Y0,X1,Y1]\n");
      return 2;
    }
    const double c[3] = {static_cast<double>(r), static_cast<double>(g), static_cast<double>(b)};
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    long n = 0;
    for (int y = box[1]; y < box[3]; ++y)
      for (int x = box[0]; x < box[2]; ++x) {
        const unsigned char* p = img.p + 3 * (static_cast<long>(y) * img.w + x);
        const double s = (p[0] * c[0] + p[1] * c[1] + p[2] * c[2]) / cc;  // the best brightness
        if (s < 0.3 || s > 1.05) continue;
        if (std::abs(p[0] - s * c[0]) <= 6 && std::abs(p[1] - s * c[1]) <= 6 && std::abs(p[2] - s * c[2]) <= 6) ++n;
      }
    std::printf("%s: %ld pixels of the hue of (%d, %d, %d) in [%d, %d) x [%d, %d)\n", argv[4], n, r, g, b, box[0], box[2], box[1], box[3]);
    return n >= std::atol(argv[3]) ? 0 : 1;
  }
  std::fprintf(stderr,
               "usage: viewer_png_check --distinct N A.png | --magenta N A.png | --no-magenta A.png | --edges N A.png |\n"
               "                        --shaded N A.png | --more-edges A.png B.png | --differ N A.png B.png |\n"
               "                        --near R,G,B N A.png | --near-box X0,Y0,X1,Y1 R,G,B N A.png |\n"
               "                        --hue R,G,B N A.png [X0,Y0,X1,Y1]\n");
  return 2;
}
