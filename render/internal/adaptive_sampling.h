#pragma once
// Adaptive sampling's decision: which 4 x 4 packets of a frame get the samples after the first.
//
// Pass 1 traces sample 0 of every pixel (the sampler's own sample 0, so a refined pixel ends up with
// exactly full sampling's samples and value) and keeps what each pixel saw in a FirstLook. Then, over
// the whole frame, a valid pixel is an edge pixel when against any valid 4-neighbour it
//   - hit another shape (ball, body link, ground, wall, distractor, sky: object-id discontinuities), or
//   - hit the same shape at depths differing by more than kDepthRatio of the nearer one, or
//   - differs in an sRGB channel by more than `threshold_levels` 8-bit levels (shading, texture),
// or when it hit an instance that moves during the exposure (the ball or a body link over its swept
// area; pixels the sweep covered but sample 0 missed are caught by the neighbour tests and the ring).
// A packet is refined when any pixel of it or of its 1-pixel ring (across packet and tile borders) is
// an edge pixel. A camera that moves during the exposure moves every pixel: the renderer then samples
// them all. Each step is a pure function of the whole first pass, so no thread count changes it.

#include <cstdint>
#include <vector>

namespace eyecatch::render::internal {

// A 10 % jump in depth between neighbouring pixels of one shape is an occluding contour of it.
inline constexpr float kDepthRatio = 0.1f;
inline constexpr std::int32_t kSkyShape = -1, kInvalidPixel = -2;

// What pass 1 saw, in image layout (index y * width + x).
struct FirstLook {
  int width = 0, height = 0;
  std::vector<std::int32_t> shape;   // shape index of the hit, kSkyShape or kInvalidPixel
  std::vector<float> depth;          // distance along the ray (+inf for the sky)
  std::vector<std::uint8_t> r, g, b;  // sRGB codes of sample 0
  std::vector<std::uint8_t> moving;  // 1: the hit instance moves during the exposure

  void Resize(int w, int h);  // contents unset until pass 1 writes them
};

// The neighbour tests of rows [y0, y1), each pair once: right[i] = 1 when pixel i and the pixel to its
// right differ (both valid), down[i] the same with the pixel below (image layout; 0 at the borders).
void MarkPairs(const FirstLook& look, float threshold_levels, int y0, int y1, std::uint8_t* right, std::uint8_t* down);

// Edge flags of the pixels of rows [y0, y1): moving, or an end of a differing pair (image layout).
void MarkEdges(const FirstLook& look, const std::uint8_t* right, const std::uint8_t* down, int y0, int y1,
               std::uint8_t* edge);

// The refined packets of the 16 x 16 tile at (x0, y0): bit b for its 4 x 4 block b (row by row), set
// when a pixel of the block or its ring is an edge pixel.
std::uint16_t RefinedPackets(const std::uint8_t* edge, int width, int height, int x0, int y0);

}  // namespace eyecatch::render::internal
