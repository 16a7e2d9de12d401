// The OpenGL back end: an OpenGL 3.3 core-profile context created off-screen by OSMesa
// (OSMesaCreateContextAttribs; Mesa llvmpipe), all GL entry points loaded through
// OSMesaGetProcAddress so that only libOSMesa is linked. Geometry is built on the CPU in
// canvas pixels: each rod is a triangle strip along its flattened path (offsets +-w(s)/2
// along averaged normals), with discs at sharp joins and at both ends (round joins and
// caps); everything of a frame goes into one vertex buffer and one draw call. Drawn into a
// 4x multisampled framebuffer object, resolved by glBlitFramebuffer into a single-sample one
// and read back; GL rows start at the bottom, so they are flipped to top-first.
//
// Only this file knows OSMesa: an EGL back end would replace the context creation in Impl.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <GL/glcorearb.h>
#include <GL/osmesa.h>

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
  // The triangle strip of a rod (pairs left/right per vertex), emitted as triangles.
  void rod(const RodDrawing& rod) {
    constexpr double kFlatten = 0.05;  // px, as the Bezier conversion
    const std::vector<Vec2> p = flattenBeziers(rod.path, kFlatten);
    if (p.size() < 2) return;
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double L = std::max(s.back(), 1e-12);
    auto halfWidth = [&](std::size_t i) {
      return 0.5 * (rod.rootWidth + (rod.tipWidth - rod.rootWidth) * s[i] / L);
    };
    // Per segment quads with their own normals; a disc where consecutive segments turn by
    // more than kJoinTurn (round join), so joins never open.
    constexpr double kJoinTurn = 0.02;  // rad: below, the wedge gap is < w * 0.01 px
    Vec2 prevDir(0.0, 0.0);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const Vec2 d = p[i + 1] - p[i];
      const double len = d.norm();
      if (len <= 1e-12) continue;
      const Vec2 t = d / len;
      const Vec2 n = perp(t);
      const double h0 = halfWidth(i), h1 = halfWidth(i + 1);
      const Vec2 l0 = p[i] + h0 * n, r0 = p[i] - h0 * n, l1 = p[i + 1] + h1 * n,
                 r1 = p[i + 1] - h1 * n;
      triangle(l0, r0, l1, rod.color);
      triangle(l1, r0, r1, rod.color);
      if (prevDir.squaredNorm() > 0.0 && std::abs(turnAngle(prevDir, t)) > kJoinTurn)
        disc(p[i], h0, rod.color);
      else if (prevDir.squaredNorm() > 0.0) {
        // Close the thin wedge between the two quads on the outer side.
        const Vec2 pn = perp(prevDir);
        triangle(p[i], p[i] + h0 * pn, p[i] + h0 * n, rod.color);
        triangle(p[i], p[i] - h0 * pn, p[i] - h0 * n, rod.color);
      }
      prevDir = t;
    }
    disc(p.front(), halfWidth(0), rod.color);
    disc(p.back(), halfWidth(p.size() - 1), rod.color);
  }
};

}  // namespace

struct GlRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> dummy;  // OSMesa's own buffer; we draw into FBOs
  GlFunctions gl;
  GLuint program = 0, pictureProgram = 0, vao = 0, vbo = 0;
  GLuint msFbo = 0, msColor = 0, fbo = 0, color = 0;
  int fboWidth = 0, fboHeight = 0;
  GLuint texture = 0;
  const Image* texturePicture = nullptr;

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
    if (msFbo) {
      gl.glDeleteFramebuffers(1, &msFbo);
      gl.glDeleteFramebuffers(1, &fbo);
      gl.glDeleteRenderbuffers(1, &msColor);
      gl.glDeleteRenderbuffers(1, &color);
    }
    constexpr int kSamples = 4;
    gl.glGenRenderbuffers(1, &msColor);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, msColor);
    gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, kSamples, GL_RGBA8, w, h);
    gl.glGenFramebuffers(1, &msFbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, msFbo);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColor);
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
  if (!OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, 16, 16)) {
    OSMesaDestroyContext(impl_->context);
    throw std::runtime_error("OpenGL: OSMesaMakeCurrent failed");
  }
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

GlRenderer::~GlRenderer() {
  if (!impl_ || !impl_->context) return;
  OSMesaMakeCurrent(impl_->context, impl_->dummy.data(), GL_UNSIGNED_BYTE, 16, 16);
  Impl& m = *impl_;
  if (m.msFbo) {
    m.gl.glDeleteFramebuffers(1, &m.msFbo);
    m.gl.glDeleteFramebuffers(1, &m.fbo);
    m.gl.glDeleteRenderbuffers(1, &m.msColor);
    m.gl.glDeleteRenderbuffers(1, &m.color);
  }
  if (m.texture) m.gl.glDeleteTextures(1, &m.texture);
  m.gl.glDeleteBuffers(1, &m.vbo);
  m.gl.glDeleteVertexArrays(1, &m.vao);
  m.gl.glDeleteProgram(m.program);
  m.gl.glDeleteProgram(m.pictureProgram);
  OSMesaDestroyContext(m.context);
}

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
  gl.glClear(GL_COLOR_BUFFER_BIT);
  gl.glEnable(GL_BLEND);
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  if (d.picture && d.picture->width > 0) {
    if (m.texturePicture != d.picture.get()) {
      if (!m.texture) gl.glGenTextures(1, &m.texture);
      gl.glActiveTexture(GL_TEXTURE0);
      gl.glBindTexture(GL_TEXTURE_2D, m.texture);
      gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, d.picture->width, d.picture->height, 0, GL_RGBA,
                      GL_UNSIGNED_BYTE, d.picture->rgba.data());
      gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      m.texturePicture = d.picture.get();
    }
    gl.glActiveTexture(GL_TEXTURE0);
    gl.glBindTexture(GL_TEXTURE_2D, m.texture);
    gl.glUseProgram(m.pictureProgram);
    gl.glUniform1i(gl.glGetUniformLocation(m.pictureProgram, "picture"), 0);
    Batch quad;
    const Vec2 a = d.pictureMin, b = d.pictureMax;
    // Texture row 0 is the picture's top row, drawn at the top (small y).
    auto put = [&](double x, double y, double u, double v) { quad.put({x, y}, {u, v, 0.0, 1.0}); };
    put(a.x(), a.y(), 0, 0);
    put(b.x(), a.y(), 1, 0);
    put(a.x(), b.y(), 0, 1);
    put(b.x(), a.y(), 1, 0);
    put(b.x(), b.y(), 1, 1);
    put(a.x(), b.y(), 0, 1);
    m.draw(m.pictureProgram, quad.v, d.width, d.height);
  }

  Batch batch;
  for (std::size_t i = 0; i < d.polygons.size(); ++i)
    batch.polygon(d.polygons[i], d.polygonColors[i]);
  for (const RodDrawing& rod : d.rods) batch.rod(rod);
  for (const Segment& s : d.segments) batch.segment(s.a, s.b, s.width, s.color);
  for (const Disc& disc : d.discs) batch.disc(disc.center, disc.radius, disc.color);
  m.draw(m.program, batch.v, d.width, d.height);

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
