#pragma once
// A photograph whose slender parts move with the rods traced over them (docs/DESIGN.md, 10,
// photographs with moving parts; the paper's section 6.2, "bringing dynamics to still images").
//
// Once per sequence (preparePhoto): each traced part becomes a ribbon around its rod's rest
// centreline (the first frame, which inverse statics makes the drawn pose), of the painted
// width plus a smooth fall-off at its sides and ends. The photo is split into a background B,
// the photo with every ribbon's core (the painted width, alpha 1) filled (harmonic
// inpainting, or a clean plate), and one texture per part, the photo with the ribbon's alpha
// M (1 in the core, a smoothstep to 0 over the fall-off), such that the part over the
// background gives the photo back at rest: M photo + (1 - M) B = photo, because B = photo
// wherever M < 1 (with a clean plate, only approximately in the fall-off band: the plate is
// taken as it is). Each frame (addPhotoMeshes) the ribbon is a
// triangle mesh whose texture coordinates are the rest vertices and whose positions are the
// same vertices on the current centreline and normal.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "superclothoid/geometry/types.h"
#include "superclothoid/render/image.h"

namespace sc::render {
using namespace sc::geometry;

struct CanvasMapping;
struct FrameDrawing;
struct TrajectoryFrame;
struct Trajectory;

// A traced part: the rod that moves it and its width as painted.
struct TracedPart {
  std::string rod;     // RodState::name
  double width = 4.0;  // scene px (the page's px), the painted stroke width
};

// The photo of a trajectory, its pictures decoded: from a drawing's <image> (the pipeline), a
// scene's or a trajectory's "render.photo" (geometry::PhotoHint; docs/FORMATS.md).
struct PhotoLayer {
  std::shared_ptr<const Image> photo;       // RGBA as decoded
  std::shared_ptr<const Image> cleanPlate;  // optional: the scene without the parts, same size
  // The files they were read from (absolute), so that a trajectory file can name them; empty
  // when the picture came from elsewhere (a data: URI not yet written to a file): such a
  // photo is not written into a file.
  std::filesystem::path photoFile, cleanPlateFile;
  Vec2 min{0.0, 0.0}, max{0.0, 0.0};  // scene px (y down): the photo's rectangle
  std::vector<TracedPart> parts;
  // Fall-off beyond the painted width on each side and past each end, photo px: at least
  // this, or half the width when that is larger (a wide part fades over a wider band).
  double falloff = 3.0;
};

// What preparePhoto computes once for a sequence.
struct PreparedPhoto {
  std::shared_ptr<const Image> background;        // photo px: the photo with every core filled
  Vec2 canvasMin{0.0, 0.0}, canvasMax{0.0, 0.0};  // canvas px of the photo's rectangle
  double photoPerCanvas = 1.0;                    // photo px per canvas px
  struct Part {
    std::string rod;
    std::shared_ptr<const Image> texture;  // premultiplied RGBA, the part's crop of the photo
    Vec2 textureOrigin{0.0, 0.0};          // photo px of the texture's top-left corner
    double halfWidth = 0.0;      // photo px: painted half width + fall-off (the mesh's half width)
    double coreHalfWidth = 0.0;  // photo px: half the painted width (alpha 1 within)
    double capLength = 0.0;      // photo px: the fall-off past each end
    std::vector<Vec2> restUv;    // the mesh's vertices at rest, texture px (ribbonRows x 4)
  };
  std::vector<Part> parts;
  double hole = 0.0;  // photo px filled by the inpainting (the cores), for the notes
};

// The rest ribbon of a part and the harmonic fill; `rest` is the trajectory's first frame.
// Parts naming no rod of the frame are left out (still in the photo). Throws InputError when
// the photo is empty or the clean plate's size differs.
std::shared_ptr<const PreparedPhoto> preparePhoto(const PhotoLayer& layer,
                                                  const Trajectory& trajectory,
                                                  const TrajectoryFrame& rest,
                                                  const CanvasMapping& mapping);

// Adds one textured mesh per part at the frame's pose.
void addPhotoMeshes(FrameDrawing& drawing, const PreparedPhoto& photo, const TrajectoryFrame& frame,
                    const CanvasMapping& mapping);

// Harmonic inpainting (Laplace's equation with the known pixels as Dirichlet values, 4-
// neighbour stencil, image borders as natural boundaries): every pixel with hole[i] != 0 is
// replaced, each channel of RGB by one sparse Cholesky solve (Eigen SimplicialLDLT) sharing
// the factorisation. Exposed for tests. A hole covering the whole image is left as it is.
Image inpaintHarmonic(const Image& image, const std::vector<std::uint8_t>& hole);

// PSNR in dB of b against a over RGB (alpha ignored), optionally only where mask != 0;
// +infinity when equal. Same sizes (asserted). Exposed for tests and benchmarks.
double psnr(const Image& a, const Image& b, const std::vector<std::uint8_t>* mask = nullptr);

}  // namespace sc::render
