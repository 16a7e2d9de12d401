// The OpenGL back end: an OpenGL 3.3 core-profile context created off-screen by OSMesa
// (OSMesaCreateContextAttribs; Mesa llvmpipe), all GL entry points loaded through
// OSMesaGetProcAddress so that only libOSMesa is linked. Geometry is built on the CPU in
// canvas pixels: each rod is a triangle strip along its flattened path (offsets +-w(s)/2
// along averaged normals), with discs at sharp joins and at both ends (round joins and
// caps, or the joins and caps of its paint). Opaque strokes are batched into one draw call;
// a fill, and a stroke that is not opaque, is drawn "stencil then cover": its triangles
// (a fan per subpath for a fill, counting windings with wrapping increments and decrements;
// the stroke's pieces, marking 1) go into the stencil buffer only, then one quad over their
// box draws the colour where the stencil says inside (nonzero: != 0; even-odd: bit 0) and
// clears it, so overlapping pieces blend once. Text is rasterised by the Cairo back end's
// Pango code into a texture and drawn as a pixel-aligned quad. Drawn into a 4x
// multisampled framebuffer object with a stencil buffer, resolved by glBlitFramebuffer into
// a single-sample one and read back; GL rows start at the bottom, so they are flipped.
//
// Only this file knows OSMesa: an EGL back end would replace the context creation in Impl.
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include <GL/glcorearb.h>
#include <GL/osmesa.h>

#include "cairo_util.h"
#include "superclothoid/geometry/angles.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

// glcorearb.h declares no pointer types for the OpenGL 1.1 entry points.
using PfnDrawArrays = void(APIENTRYP)(GLenum, GLint, GLsizei);
using PfnGenTextures = void(APIENTRYP)(GLsizei, GLuint*);
using PfnDeleteTextures = void(APIENTRYP)(GLsizei, const GLuint*);
using PfnBindTexture = void(APIENTRYP)(GLenum, GLuint);

#define SC_GL_FUNCTIONS(X)                                                     \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                               \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)                         \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                               \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                             \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)                       \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)                             \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, glRenderbufferStorageMultisample) \
  X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)                       \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)               \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)                 \
  X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer)                               \
  X(PFNGLVIEWPORTPROC, glViewport)                                             \
  X(PFNGLCLEARCOLORPROC, glClearColor)                                         \
  X(PFNGLCLEARPROC, glClear)                                                   \
  X(PFNGLCREATESHADERPROC, glCreateShader)                                     \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                                     \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                                     \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                                   \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                                       \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                             \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                                   \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                                   \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                                     \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                                       \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                     \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                                         \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                         \
  X(PFNGLUNIFORM2FPROC, glUniform2f)                                           \
  X(PFNGLUNIFORM4FPROC, glUniform4f)                                           \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                                           \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                               \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)                         \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                               \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                                         \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                                   \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                                         \
  X(PFNGLBUFFERDATAPROC, glBufferData)                                         \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)               \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)                       \
  X(PfnDrawArrays, glDrawArrays)                                               \
  X(PFNGLENABLEPROC, glEnable)                                                 \
  X(PFNGLDISABLEPROC, glDisable)                                               \
  X(PFNGLBLENDFUNCSEPARATEPROC, glBlendFuncSeparate)                           \
  X(PFNGLREADPIXELSPROC, glReadPixels)                                         \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                                         \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                                       \
  X(PfnGenTextures, glGenTextures)                                             \
  X(PfnDeleteTextures, glDeleteTextures)                                       \
  X(PfnBindTexture, glBindTexture)                                             \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                                         \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                                   \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                                   \
  X(PFNGLFINISHPROC, glFinish)                                                 \
  X(PFNGLSTENCILFUNCPROC, glStencilFunc)                                       \
  X(PFNGLSTENCILOPPROC, glStencilOp)                                           \
  X(PFNGLSTENCILOPSEPARATEPROC, glStencilOpSeparate)                           \
  X(PFNGLSTENCILMASKPROC, glStencilMask)                                       \
  X(PFNGLCOLORMASKPROC, glColorMask)                                           \
  X(PFNGLCLEARSTENCILPROC, glClearStencil)                                     \
  X(PFNGLGETERRORPROC, glGetError)

struct GlFunctions {
#define SC_DECLARE(type, name) type name = nullptr;
  SC_GL_FUNCTIONS(SC_DECLARE)
#undef SC_DECLARE
  void load() {
#define SC_LOAD(type, name)                                   \
  name = reinterpret_cast<type>(OSMesaGetProcAddress(#name)); \
  if (!name) throw std::runtime_error("OpenGL: OSMesa has no entry point " #name);
    SC_GL_FUNCTIONS(SC_LOAD)
#undef SC_LOAD
  }
};

constexpr const char* kColorVertex = R"(#version 330 core
layout(location = 0) in vec2 position;  // canvas px, y down
layout(location = 1) in vec4 color;
uniform vec2 canvas;
out vec4 vColor;
void main() {
  gl_Position = vec4(position.x / canvas.x * 2.0 - 1.0, 1.0 - position.y / canvas.y * 2.0, 0.0, 1.0);
  vColor = color;
})";
constexpr const char* kColorFragment = R"(#version 330 core
in vec4 vColor;
out vec4 fragColor;
void main() { fragColor = vColor; })";
constexpr const char* kPictureVertex = R"(#version 330 core
layout(location = 0) in vec2 position;
layout(location = 1) in vec4 color;  // xy: texture coordinates
uniform vec2 canvas;
out vec2 uv;
void main() {
  gl_Position = vec4(position.x / canvas.x * 2.0 - 1.0, 1.0 - position.y / canvas.y * 2.0, 0.0, 1.0);
  uv = color.xy;
})";
constexpr const char* kPictureFragment = R"(#version 330 core
in vec2 uv;
uniform sampler2D picture;
out vec4 fragColor;
void main() { fragColor = texture(picture, uv); })";

struct Vertex {
  float x, y, r, g, b, a;
};

class Batch {
 public:
  std::vector<Vertex> v;
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Rgba& col) {
    put(a, col);
    put(b, col);
    put(c, col);
  }
  void put(const Vec2& p, const Rgba& c) {
    v.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(c.r),
                 static_cast<float>(c.g), static_cast<float>(c.b), static_cast<float>(c.a)});
  }
  void disc(const Vec2& c, double r, const Rgba& col) {
    if (r <= 0.0) return;
    // Chord error r (1 - cos(pi / n)) <= 0.05 px.
    const int n = std::clamp(
        static_cast<int>(std::ceil(M_PI / std::acos(std::max(-1.0, 1.0 - 0.05 / r)))), 8, 256);
    Vec2 prev = c + Vec2(r, 0.0);
    for (int i = 1; i <= n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      const Vec2 p = c + r * Vec2(std::cos(a), std::sin(a));
      triangle(c, prev, p, col);
      prev = p;
    }
  }
  void polygon(const std::vector<Vec2>& poly, const Rgba& col) {  // convex
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) triangle(poly[0], poly[i], poly[i + 1], col);
  }
  void segment(const Vec2& a, const Vec2& b, double w, const Rgba& col) {
    const Vec2 d = b - a;
    if (d.norm() > 0.0) {
      const Vec2 n = perp(d.normalized()) * (0.5 * w);
      triangle(a + n, a - n, b + n, col);
      triangle(b + n, a - n, b - n, col);
    }
    disc(a, 0.5 * w, col);
    disc(b, 0.5 * w, col);
  }
  void quad(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, const Rgba& col) {
    triangle(a, b, c, col);
    triangle(a, c, d, col);
  }
  // The stroke of a polyline as triangles (they overlap: opaque, or drawn through the
  // stencil): a quad per segment with its own normal; at a vertex where consecutive segments
  // turn by more than kJoinTurn the join of `join` (round: a disc; bevel: the outer triangle;
  // miter: and the miter's tip while 1 / cos(turn / 2) <= miterLimit, SVG 1.1, 11.4), below it
  // the thin wedges closed on both sides; caps at the ends of an open polyline. h: the
  // half-width at each point.
  void stroke(std::vector<Vec2> p, std::vector<double> h, bool closed, LineCap cap, LineJoin join,
              double miterLimit, const Rgba& col) {
    // Drop repeated points (no direction), and for a closed polyline the closing repeat.
    std::vector<Vec2> q;
    std::vector<double> hq;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (q.empty() || (p[i] - q.back()).norm() > 1e-12) {
        q.push_back(p[i]);
        hq.push_back(h[i]);
      }
    if (closed && q.size() > 2 && (q.front() - q.back()).norm() <= 1e-9) {
      q.pop_back();
      hq.pop_back();
    }
    if (q.size() < 2) {
      if (!q.empty() && cap == LineCap::Round) disc(q[0], hq[0], col);
      return;
    }
    closed = closed && q.size() > 2;
    const std::size_t n = q.size();
    const std::size_t segments = closed ? n : n - 1;
    auto dir = [&](std::size_t i) { return (q[(i + 1) % n] - q[i]).normalized(); };
    constexpr double kJoinTurn = 0.02;  // rad: below, the wedge gap is < w * 0.01 px
    for (std::size_t i = 0; i < segments; ++i) {
      const std::size_t j = (i + 1) % n;
      const Vec2 nrm = perp(dir(i));
      quad(q[i] + hq[i] * nrm, q[i] - hq[i] * nrm, q[j] - hq[j] * nrm, q[j] + hq[j] * nrm, col);
    }
    for (std::size_t i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
      const Vec2 tin = dir((i + n - 1) % n), tout = dir(i);
      const Vec2 nin = perp(tin), nout = perp(tout);
      const double hw = hq[i];
      const double turn = turnAngle(tin, tout);
      if (std::abs(turn) <= kJoinTurn) {
        triangle(q[i], q[i] + hw * nin, q[i] + hw * nout, col);
        triangle(q[i], q[i] - hw * nin, q[i] - hw * nout, col);
        continue;
      }
      if (join == LineJoin::Round) {
        disc(q[i], hw, col);
        continue;
      }
      const double side = nin.dot(tout) < 0.0 ? 1.0 : -1.0;  // the outer side of the turn
      const Vec2 a = q[i] + side * hw * nin, b = q[i] + side * hw * nout;
      triangle(q[i], a, b, col);
      const double ratio = 1.0 / std::cos(0.5 * std::abs(turn));
      if (join == LineJoin::Miter && ratio <= miterLimit) {
        const Vec2 tip = q[i] + side * hw * ratio * (nin + nout).normalized();
        triangle(a, tip, b, col);
      }
    }
    if (closed) return;
    auto capAt = [&](const Vec2& c, double hw, const Vec2& outward) {
      if (cap == LineCap::Round) {
        disc(c, hw, col);
      } else if (cap == LineCap::Square) {
        const Vec2 nrm = perp(outward);
        quad(c + hw * nrm, c - hw * nrm, c - hw * nrm + hw * outward, c + hw * nrm + hw * outward,
             col);
      }
    };
    capAt(q.front(), hq.front(), -dir(0));
    capAt(q.back(), hq.back(), dir(n - 2));
  }
  // A rod: its flattened path stroked with widths from root to tip linear in arc length.
  void rod(const RodDrawing& rod) {
    constexpr double kFlatten = 0.05;  // px, as the Bezier conversion
    const std::vector<Vec2> p = flattenBeziers(rod.path, kFlatten);
    if (p.size() < 2) return;
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double L = std::max(s.back(), 1e-12);
    std::vector<double> h(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      h[i] = 0.5 * (rod.rootWidth + (rod.tipWidth - rod.rootWidth) * s[i] / L);
    const bool tapered = std::abs(rod.tipWidth - rod.rootWidth) > 1e-9;
    // Tapered rods: round joins and caps, as the Cairo back end's tapered outline.
    stroke(p, h, rod.closed, tapered ? LineCap::Round : rod.cap,
           tapered ? LineJoin::Round : rod.join, rod.miterLimit, rod.color);
  }
  // Fill triangles: a fan from the first point of each subpath (closed implicitly, as SVG
  // fills); their windings counted in the stencil give the inside for either fill rule.
  void fan(const std::vector<Vec2>& p, const Rgba& col) {
    for (std::size_t i = 1; i + 1 < p.size(); ++i) triangle(p[0], p[i], p[i + 1], col);
  }
};

}  // namespace

struct GlRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> dummy;  // OSMesa's own buffer; we draw into FBOs
  GlFunctions gl;
  GLuint program = 0, pictureProgram = 0, vao = 0, vbo = 0;
  GLuint msFbo = 0, msColor = 0, msStencil = 0, fbo = 0, color = 0;
  int fboWidth = 0, fboHeight = 0;
  GLuint texture = 0;
  const Image* texturePicture = nullptr;
  GLuint textTexture = 0;
  // Mesh textures (a photo's parts), uploaded once while a drawing still holds them.
  std::map<const Image*, std::pair<std::shared_ptr<const Image>, GLuint>> meshTextures;

  // Everything is released here, so that a constructor that throws part way (no entry
  // point, a shader that does not compile) leaks neither GL objects nor the context.
  ~Impl() {
    if (!context) return;
    OSMesaMakeCurrent(context, dummy.data(), GL_UNSIGNED_BYTE, 16, 16);
    if (gl.glGetError) {  // every entry point loaded
      deleteFramebuffers();
      if (texture) gl.glDeleteTextures(1, &texture);
      if (textTexture) gl.glDeleteTextures(1, &textTexture);
      for (auto& [key, entry] : meshTextures) gl.glDeleteTextures(1, &entry.second);
      if (vbo) gl.glDeleteBuffers(1, &vbo);
      if (vao) gl.glDeleteVertexArrays(1, &vao);
      if (program) gl.glDeleteProgram(program);
      if (pictureProgram) gl.glDeleteProgram(pictureProgram);
    }
    OSMesaDestroyContext(context);
  }
  void deleteFramebuffers() {
    if (!msFbo) return;
    gl.glDeleteFramebuffers(1, &msFbo);
    gl.glDeleteFramebuffers(1, &fbo);
    gl.glDeleteRenderbuffers(1, &msColor);
    gl.glDeleteRenderbuffers(1, &msStencil);
    gl.glDeleteRenderbuffers(1, &color);
    msFbo = fbo = msColor = msStencil = color = 0;
  }

  GLuint compile(GLenum type, const char* source) {
    const GLuint s = gl.glCreateShader(type);
    gl.glShaderSource(s, 1, &source, nullptr);
    gl.glCompileShader(s);
    GLint ok = 0;
    gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024];
      gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("OpenGL: shader compilation failed: ") + log);
    }
    return s;
  }
  GLuint link(const char* vs, const char* fs) {
    const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
    const GLuint p = gl.glCreateProgram();
    gl.glAttachShader(p, v);
    gl.glAttachShader(p, f);
    gl.glLinkProgram(p);
    gl.glDeleteShader(v);
    gl.glDeleteShader(f);
    GLint ok = 0;
    gl.glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("OpenGL: shader program did not link");
    return p;
  }

  void resize(int w, int h) {
    if (w == fboWidth && h == fboHeight) return;
    deleteFramebuffers();
    constexpr int kSamples = 4;
    gl.glGenRenderbuffers(1, &msColor);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, msColor);
    gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_RGBA8, w, h);
    gl.glGenRenderbuffers(1, &msStencil);  // per sample: fills and strokes stay antialiased
    gl.glBindRenderbuffer(GL_RENDERBUFFER, msStencil);
    gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_DEPTH24_STENCIL8, w, h);
    gl.glGenFramebuffers(1, &msFbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, msFbo);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColor);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 msStencil);
    if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: the 4x multisampled framebuffer is incomplete");
    gl.glGenRenderbuffers(1, &color);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, color);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl.glGenFramebuffers(1, &fbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: the resolve framebuffer is incomplete");
    fboWidth = w;
    fboHeight = h;
  }

  void draw(GLuint prog, const std::vector<Vertex>& v, int w, int h) {
    if (v.empty()) return;
    gl.glUseProgram(prog);
    gl.glUniform2f(gl.glGetUniformLocation(prog, "canvas"), static_cast<float>(w),
                   static_cast<float>(h));
    gl.glBindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
                    GL_STREAM_DRAW);
    gl.glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(v.size()));
  }

  // Stencil then cover (see the top of the file): `pieces` only into the stencil, then the
  // colour over their box where inside, the stencil cleared on the way.
  enum class Cover { NonZero, EvenOdd, Marked };
  void stencilThenCover(const std::vector<Vertex>& pieces, const Rgba& col, Cover rule, int w,
                        int h) {
    if (pieces.empty()) return;
    float x0 = pieces[0].x, x1 = x0, y0 = pieces[0].y, y1 = y0;
    for (const Vertex& v : pieces) {
      x0 = std::min(x0, v.x);
      x1 = std::max(x1, v.x);
      y0 = std::min(y0, v.y);
      y1 = std::max(y1, v.y);
    }
    gl.glEnable(GL_STENCIL_TEST);
    gl.glStencilMask(0xff);
    gl.glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    if (rule == Cover::Marked) {
      gl.glStencilFunc(GL_ALWAYS, 1, 0xff);
      gl.glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    } else {
      gl.glStencilFunc(GL_ALWAYS, 0, 0xff);
      gl.glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_KEEP, GL_INCR_WRAP);
      gl.glStencilOpSeparate(GL_BACK, GL_KEEP, GL_KEEP, GL_DECR_WRAP);
    }
    draw(program, pieces, w, h);
    gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    // Increments and decrements change the count's parity each: bit 0 is the even-odd rule.
    gl.glStencilFunc(GL_NOTEQUAL, 0, rule == Cover::EvenOdd ? 0x01 : 0xff);
    gl.glStencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
    Batch box;
    const Vec2 a(x0 - 1.0, y0 - 1.0), b(x1 + 1.0, y1 + 1.0);
    box.quad(a, {b.x(), a.y()}, b, {a.x(), b.y()}, col);
    draw(program, box.v, w, h);
    gl.glDisable(GL_STENCIL_TEST);
  }

  // A texture drawn as the quad [a, b] (canvas px) with the picture program.
  void texturedQuad(GLuint tex, const Vec2& a, const Vec2& b, int w, int h) {
    gl.glActiveTexture(GL_TEXTURE0);
    gl.glBindTexture(GL_TEXTURE_2D, tex);
    gl.glUseProgram(pictureProgram);
    gl.glUniform1i(gl.glGetUniformLocation(pictureProgram, "picture"), 0);
    Batch quad;
    // Texture row 0 is the picture's top row, drawn at the top (small y).
    auto put = [&](double x, double y, double u, double v) { quad.put({x, y}, {u, v, 0.0, 1.0}); };
    put(a.x(), a.y(), 0, 0);
    put(b.x(), a.y(), 1, 0);
    put(a.x(), b.y(), 0, 1);
    put(b.x(), a.y(), 1, 0);
    put(b.x(), b.y(), 1, 1);
    put(a.x(), b.y(), 0, 1);
    draw(pictureProgram, quad.v, w, h);
  }
  GLuint meshTexture(const std::shared_ptr<const Image>& image) {
    auto it = meshTextures.find(image.get());
    if (it != meshTextures.end() && it->second.first == image) return it->second.second;
    GLuint tex = 0;
    if (it != meshTextures.end()) {
      tex = it->second.second;
      meshTextures.erase(it);
    } else {
      gl.glGenTextures(1, &tex);
    }
    upload(tex, *image);  // premultiplied RGBA, drawn with GL_ONE, GL_ONE_MINUS_SRC_ALPHA
    meshTextures.emplace(image.get(), std::make_pair(image, tex));
    return tex;
  }
  // The meshes of a drawing: premultiplied textures, bilinear, transparent outside (each
  // texture has a transparent border and clamps to its edge).
  void drawMeshes(const std::vector<TexturedMesh>& meshes, int w, int h) {
    if (meshes.empty()) return;
    gl.glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    for (const TexturedMesh& mesh : meshes) {
      if (!mesh.texture || mesh.texture->width <= 0 || mesh.texture->height <= 0) continue;
      const GLuint tex = meshTexture(mesh.texture);
      gl.glActiveTexture(GL_TEXTURE0);
      gl.glBindTexture(GL_TEXTURE_2D, tex);
      gl.glUseProgram(pictureProgram);
      gl.glUniform1i(gl.glGetUniformLocation(pictureProgram, "picture"), 0);
      const double tw = mesh.texture->width, th = mesh.texture->height;
      Batch b;
      for (const auto& t : mesh.triangles)
        for (const int k : t)
          b.put(mesh.positions[k], {mesh.uv[k].x() / tw, mesh.uv[k].y() / th, 0.0, 1.0});
      draw(pictureProgram, b.v, w, h);
    }
    gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  void upload(GLuint tex, const Image& image) {
    gl.glActiveTexture(GL_TEXTURE0);
    gl.glBindTexture(GL_TEXTURE_2D, tex);
    gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA,
                    GL_UNSIGNED_BYTE, image.rgba.data());
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
};

GlRenderer::GlRenderer() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context)
    throw std::runtime_error("OpenGL: OSMesa could not create an OpenGL 3.3 core context");
  impl_->dummy.assign(16 * 16 * 4, 0);
  // From here on a throw destroys impl_, whose destructor releases the context.
  if (!OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, 16, 16))
    throw std::runtime_error("OpenGL: OSMesaMakeCurrent failed");
  Impl& m = *impl_;
  m.gl.load();
  m.program = m.link(kColorVertex, kColorFragment);
  m.pictureProgram = m.link(kPictureVertex, kPictureFragment);
  m.gl.glGenVertexArrays(1, &m.vao);
  m.gl.glBindVertexArray(m.vao);
  m.gl.glGenBuffers(1, &m.vbo);
  m.gl.glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  m.gl.glEnableVertexAttribArray(0);
  m.gl.glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  m.gl.glEnableVertexAttribArray(1);
  m.gl.glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                             reinterpret_cast<void*>(2 * sizeof(float)));
}

GlRenderer::~GlRenderer() = default;

Image GlRenderer::render(const FrameDrawing& d) {
  Impl& m = *impl_;
  // The context may have been made current elsewhere on this thread; OSMesa is per thread.
  if (OSMesaGetCurrentContext() != m.context &&
      !OSMesaMakeCurrent(m.context, m.dummy.data(), GL_UNSIGNED_BYTE, 16, 16))
    throw std::runtime_error("OpenGL: OSMesaMakeCurrent failed");
  const auto& gl = m.gl;
  m.resize(d.width, d.height);
  gl.glBindVertexArray(m.vao);
  gl.glBindFramebuffer(GL_FRAMEBUFFER, m.msFbo);
  gl.glViewport(0, 0, d.width, d.height);
  gl.glClearColor(static_cast<float>(d.background.r), static_cast<float>(d.background.g),
                  static_cast<float>(d.background.b), static_cast<float>(d.background.a));
  gl.glClearStencil(0);
  gl.glStencilMask(0xff);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  gl.glEnable(GL_BLEND);
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  if (d.picture && d.picture->width > 0) {
    if (m.texturePicture != d.picture.get()) {
      if (!m.texture) gl.glGenTextures(1, &m.texture);
      m.upload(m.texture, *d.picture);
      m.texturePicture = d.picture.get();
    }
    m.texturedQuad(m.texture, d.pictureMin, d.pictureMax, d.width, d.height);
  }
  m.drawMeshes(d.meshes, d.width, d.height);

  // Opaque pieces are collected and drawn together; anything else first flushes them, so
  // the z order holds.
  Batch batch;
  auto flush = [&] {
    m.draw(m.program, batch.v, d.width, d.height);
    batch.v.clear();
  };
  for (std::size_t i = 0; i < d.polygons.size(); ++i)
    batch.polygon(d.polygons[i], d.polygonColors[i]);
  auto strokePieces = [&](const Rgba& col, const std::function<void(Batch&)>& build) {
    if (col.a >= 1.0) {
      build(batch);
      return;
    }
    flush();
    Batch pieces;
    build(pieces);
    m.stencilThenCover(pieces.v, col, Impl::Cover::Marked, d.width, d.height);
  };
  auto drawRod = [&](const RodDrawing& rod) {
    if (rod.fill) {
      flush();
      Batch pieces;
      pieces.fan(flattenBeziers(rod.path, 0.05), *rod.fill);
      m.stencilThenCover(pieces.v, *rod.fill,
                         rod.evenOdd ? Impl::Cover::EvenOdd : Impl::Cover::NonZero, d.width,
                         d.height);
    }
    if (rod.stroked) strokePieces(rod.color, [&](Batch& b) { b.rod(rod); });
  };
  auto drawPath = [&](const PathDrawing& path) {
    if (path.fill) {
      flush();
      Batch pieces;
      for (const PathDrawing::Subpath& sp : path.subpaths) pieces.fan(sp.points, *path.fill);
      m.stencilThenCover(pieces.v, *path.fill,
                         path.evenOdd ? Impl::Cover::EvenOdd : Impl::Cover::NonZero, d.width,
                         d.height);
    }
    if (path.stroke)
      strokePieces(*path.stroke, [&](Batch& b) {
        for (const PathDrawing::Subpath& sp : path.subpaths)
          b.stroke(sp.points, std::vector<double>(sp.points.size(), 0.5 * path.strokeWidth),
                   sp.closed, path.cap, path.join, path.miterLimit, *path.stroke);
      });
  };
  auto drawText = [&](const TextDrawing& text) {
    int x0 = 0, y0 = 0;
    const Image image = detail::rasterizeText(text, d.width, d.height, x0, y0);
    if (image.width == 0 || image.height == 0) return;
    flush();
    if (!m.textTexture) gl.glGenTextures(1, &m.textTexture);
    m.upload(m.textTexture, image);
    // Pixel-aligned: every texel centre on a pixel centre, so the linear filter copies.
    m.texturedQuad(m.textTexture, Vec2(x0, y0), Vec2(x0 + image.width, y0 + image.height), d.width,
                   d.height);
  };
  if (d.items.empty()) {
    for (const RodDrawing& rod : d.rods) drawRod(rod);
  } else {
    for (const DrawItem& item : d.items) {
      switch (item.kind) {
        case DrawItem::Kind::Rod: drawRod(d.rods.at(item.index)); break;
        case DrawItem::Kind::Path: drawPath(d.paths.at(item.index)); break;
        case DrawItem::Kind::Text: drawText(d.texts.at(item.index)); break;
      }
    }
  }
  for (const Segment& s : d.segments) batch.segment(s.a, s.b, s.width, s.color);
  for (const Disc& disc : d.discs) batch.disc(disc.center, disc.radius, disc.color);
  flush();

  gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msFbo);
  gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo);
  gl.glBlitFramebuffer(0, 0, d.width, d.height, 0, 0, d.width, d.height, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
  gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  Image flipped(d.width, d.height);
  gl.glReadPixels(0, 0, d.width, d.height, GL_RGBA, GL_UNSIGNED_BYTE, flipped.rgba.data());
  if (const GLenum err = gl.glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(err) + " while rendering");
  Image image(d.width, d.height);
  const std::size_t row = static_cast<std::size_t>(d.width) * 4;
  for (int y = 0; y < d.height; ++y)
    std::memcpy(image.pixel(0, y), flipped.pixel(0, d.height - 1 - y), row);
  return image;
}

}  // namespace sc::render
