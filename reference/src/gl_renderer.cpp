#include "nprt/reference/gl_renderer.hpp"

#include "nprt/core/error.hpp"
#include "nprt/reference/gl_context.hpp"
#include "nprt/shading/glsl_sources.hpp"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace nprt::reference {

namespace {

// A style's program from the table (styles.hpp): styles.glsl, then a main() that calls the
// style's vertex function (and sets gl_Position = mvp * position, as the CPU backend does) or its
// fragment function (and writes gl_PrimitiveID to the second attachment).
std::string vertexShader(const shading::StyleInfo& st) {
  return std::string("#version 450 core\n") + shading::kGlslStyles + R"glsl(
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 hatch01;
layout(location = 3) in vec2 hatch2;
layout(location = 4) in float curvature;
uniform mat4 mvp;
uniform Uniforms u;
out )glsl" +
         std::string(st.varyings) + R"glsl( v;
void main() {
  gl_Position = mvp * vec4(position, 1.0);
  v = )glsl" +
         std::string(st.vertex) +
         R"glsl(Vertex(Attributes(position, normal, hatch01.xy, hatch01.zw, hatch2, curvature,
                         vec3(equal(ivec3(gl_VertexID % 3), ivec3(0, 1, 2)))), u);
}
)glsl";
}

std::string fragmentShader(const shading::StyleInfo& st) {
  return std::string("#version 450 core\n#define NPRT_GLSL_FRAGMENT_STAGE 1\n") + shading::kGlslStyles + "\nin " +
         std::string(st.varyings) + R"glsl( v;
uniform Uniforms u;
uniform Textures textures;
layout(location = 0) out vec4 fragColour;
layout(location = 1) out uint primitiveId;
void main() {
  Fragment f = Fragment(gl_FragCoord.xyz, uint(gl_PrimitiveID), gl_FrontFacing);
  fragColour = )glsl" +
         std::string(st.fragment) + "Fragment(v, " +
         (st.derivatives() ? std::string(st.vertex) + "Dx(v), " + std::string(st.vertex) + "Dy(v), " : std::string()) +
         R"glsl(u, textures, f);
  primitiveId = uint(gl_PrimitiveID);
}
)glsl";
}

const char* kLineVertexShader = R"glsl(#version 450 core
layout(location = 0) in vec3 position;
uniform mat4 mvp;
void main() { gl_Position = mvp * vec4(position, 1.0); }
)glsl";

const char* kLineFragmentShader = R"glsl(#version 450 core
uniform vec3 lineColour;
layout(location = 0) out vec4 fragColour;
layout(location = 1) out uint primitiveId;
void main() {
  fragColour = vec4(lineColour, 1.0);
  primitiveId = uint(gl_PrimitiveID);
}
)glsl";

/// A compiled shader object, deleted with the object: after the link, or when a compile or the
/// link throws (nothing is left behind by a failing program).
struct Shader {
  GLuint id;
  Shader(GLenum type, const std::string& src) : id(glCreateShader(type)) {
    const char* p = src.c_str();
    glShaderSource(id, 1, &p, nullptr);
    glCompileShader(id);
    GLint ok = 0;
    glGetShaderiv(id, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096];
      glGetShaderInfoLog(id, sizeof log, nullptr, log);
      glDeleteShader(id);
      throw Error(std::string("GLSL compile error: ") + log);
    }
  }
  ~Shader() { glDeleteShader(id); }
  Shader(const Shader&) = delete;
  Shader& operator=(const Shader&) = delete;
};

GLuint link(const std::string& vs, const std::string& fs) {
  const Shader v(GL_VERTEX_SHADER, vs), f(GL_FRAGMENT_SHADER, fs);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v.id);
  glAttachShader(p, f.id);
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw Error(std::string("GLSL link error: ") + log);
  }
  return p; // its shaders are deleted with v and f, kept by GL while attached
}

void check(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%04X", static_cast<unsigned>(e)); // as GL's headers spell them
    throw Error(std::string("OpenGL error ").append(hex).append(" in ").append(where));
  }
}

GLenum depthFunc(raster::DepthFunc f) {
  switch (f) {
  case raster::DepthFunc::Less: return GL_LESS;
  case raster::DepthFunc::LEqual: return GL_LEQUAL;
  case raster::DepthFunc::Always: return GL_ALWAYS;
  }
  return GL_LESS;
}

/// Fixed-function state as raster::DrawState describes it.
void applyState(const raster::DrawState& st) {
  if (st.depthTest)
    glEnable(GL_DEPTH_TEST);
  else
    glDisable(GL_DEPTH_TEST);
  glDepthFunc(depthFunc(st.depthFunc));
  glDepthMask(st.depthWrite ? GL_TRUE : GL_FALSE);
  const GLboolean c = st.colourWrite ? GL_TRUE : GL_FALSE;
  glColorMaski(0, c, c, c, c);
  glFrontFace(GL_CCW);
  if (st.cull == raster::CullMode::None)
    glDisable(GL_CULL_FACE);
  else {
    glEnable(GL_CULL_FACE);
    glCullFace(st.cull == raster::CullMode::Back ? GL_BACK : GL_FRONT);
  }
  if (st.offsetFactor != 0.0F || st.offsetUnits != 0.0F) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(st.offsetFactor, st.offsetUnits);
  } else {
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
  if (st.blend) {
    glEnablei(GL_BLEND, 0);
    glBlendFunci(0, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  } else {
    glDisablei(GL_BLEND, 0);
  }
  glLineWidth(st.lineWidth);
}

/// An FBO with the three attachments; deleted with the object. With samples > 1 they are
/// multisampled textures (fixed sample locations), which a shader can read sample by sample.
struct Fbo {
  GLuint fbo = 0, colour = 0, depth = 0, prim = 0;
  int width = 0, height = 0, samples = 1;
  Fbo(int w, int h, int n) : width(w), height(h), samples(n) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto attach = [&](GLenum format, GLenum attachment) {
      GLuint r = 0;
      if (n > 1) {
        glGenTextures(1, &r);
        glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, r);
        glTexStorage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, n, format, w, h, GL_TRUE);
        glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D_MULTISAMPLE, r, 0);
      } else {
        glGenRenderbuffers(1, &r);
        glBindRenderbuffer(GL_RENDERBUFFER, r);
        glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, r);
      }
      return r;
    };
    colour = attach(GL_RGBA8, GL_COLOR_ATTACHMENT0);
    prim = attach(GL_R32UI, GL_COLOR_ATTACHMENT1);
    depth = attach(GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    const GLenum bufs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error("OpenGL: incomplete framebuffer");
  }
  ~Fbo() {
    const GLuint names[] = {colour, prim, depth};
    if (samples > 1)
      glDeleteTextures(3, names);
    else
      glDeleteRenderbuffers(3, names);
    glDeleteFramebuffers(1, &fbo);
  }
  Fbo(const Fbo&) = delete;
  Fbo& operator=(const Fbo&) = delete;
};

/// A linked program, deleted with the object.
struct Program {
  GLuint id = 0;
  Program() = default;
  Program(const std::string& vs, const std::string& fs) : id(link(vs, fs)) {}
  ~Program() {
    if (id) glDeleteProgram(id);
  }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  GLint at(const char* name) const { return glGetUniformLocation(id, name); }
};

} // namespace

/// Copies sample `s` of a multisampled FBO's attachments into a single-sampled one: colour,
/// primitive id, and depth through gl_FragDepth (a D24 value read as a float and written back as
/// one is the same value), one fragment a pixel.
const char* const kSampleCopyVertex = R"glsl(#version 450 core
void main() { gl_Position = vec4(vec2(gl_VertexID & 1, gl_VertexID >> 1) * 4.0 - 1.0, 0.0, 1.0); }
)glsl";
const char* const kSampleCopyFragment = R"glsl(#version 450 core
uniform sampler2DMS colourSamples;
uniform usampler2DMS primSamples;
uniform sampler2DMS depthSamples;
uniform int s;
layout(location = 0) out vec4 colour;
layout(location = 1) out uint primitiveId;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  colour = texelFetch(colourSamples, p, s);
  primitiveId = texelFetch(primSamples, p, s).r;
  gl_FragDepth = texelFetch(depthSamples, p, s).r;
}
)glsl";

struct GlRenderer::Impl {
  GLuint vao = 0, lineVao = 0, markerVao = 0, emptyVao = 0, vbo[8] = {}, tex = 0;
  std::size_t indexCount = 0;
  std::unique_ptr<Program> program, lineProgram, sampleCopy;
  std::unique_ptr<Fbo> fbo, resolved; ///< resolved: with multisampling, the single-sampled target

  Impl() {
    glGenVertexArrays(1, &vao);
    glGenVertexArrays(1, &lineVao);
    glGenVertexArrays(1, &markerVao);
    glGenVertexArrays(1, &emptyVao);
    glGenBuffers(8, vbo);
  }
  ~Impl() {
    program.reset(), lineProgram.reset(), sampleCopy.reset(), fbo.reset(), resolved.reset();
    if (tex) glDeleteTextures(1, &tex);
    glDeleteBuffers(8, vbo);
    glDeleteVertexArrays(1, &emptyVao);
    glDeleteVertexArrays(1, &markerVao);
    glDeleteVertexArrays(1, &lineVao);
    glDeleteVertexArrays(1, &vao);
  }
};

GlRenderer::GlRenderer() : impl_(std::make_unique<Impl>()) { check("creating the renderer's objects"); }
GlRenderer::~GlRenderer() = default;

void GlRenderer::upload(const shading::Scene& s) {
  while (glGetError() != GL_NO_ERROR) {
  }
  if (s.state.primitiveIdBase != 0) throw Error("the GL backend draws with primitiveIdBase 0 only");
  Impl& g = *impl_;
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.positions.size() * sizeof(glm::vec3)), s.positions.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo[1]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.normals.size() * sizeof(glm::vec3)), s.normals.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(1);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.vbo[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.indices.size() * sizeof(std::uint32_t)),
               s.indices.data(), GL_STATIC_DRAW);
  g.indexCount = s.indices.size();

  const shading::StyleInfo& style = shading::styleInfo(s.style);
  if (style.hatching()) {
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo[3]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.hatch.size() * sizeof(s.hatch[0])), s.hatch.data(),
                 GL_STATIC_DRAW);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(s.hatch[0]), nullptr);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, sizeof(s.hatch[0]),
                          reinterpret_cast<const void*>(4 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glEnableVertexAttribArray(3);
    // The same texels and sampler state as the CPU backend's.
    auto wrap = [](raster::Wrap w) {
      return w == raster::Wrap::Repeat        ? GL_REPEAT
             : w == raster::Wrap::ClampToEdge ? GL_CLAMP_TO_EDGE
                                              : GL_MIRRORED_REPEAT;
    };
    if (g.tex) glDeleteTextures(1, &g.tex);
    glGenTextures(1, &g.tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (s.tamTexture) { // every level as the CPU backend has it (not glGenerateMipmap's)
      const raster::Texture& t = *s.tamTexture;
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D_ARRAY, g.tex);
      for (int i = 0; i < t.levelCount(); ++i) {
        const raster::TextureLevel& l = t.level(i);
        glTexImage3D(GL_TEXTURE_2D_ARRAY, i, GL_RGBA8, l.width, l.height, l.depth, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     l.texels.data());
      }
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, wrap(s.tamSampler.wrapS));
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, wrap(s.tamSampler.wrapT));
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_BASE_LEVEL, 0);
      glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, t.levelCount() - 1);
    } else {
      const raster::Texture& t = *s.hatchTexture;
      const raster::TextureLevel& l = t.level(0);
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_3D, g.tex);
      glTexImage3D(GL_TEXTURE_3D, 0, GL_R8, l.width, l.height, l.depth, 0, GL_RED, GL_UNSIGNED_BYTE, l.texels.data());
      const GLint lin = s.hatchSampler.magFilter == raster::Filter::Linear ? GL_LINEAR : GL_NEAREST;
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, lin);
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, lin);
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, wrap(s.hatchSampler.wrapS));
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, wrap(s.hatchSampler.wrapT));
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, wrap(s.hatchSampler.wrapR));
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
    }
  } else {
    glDisableVertexAttribArray(2);
    glDisableVertexAttribArray(3);
  }
  if (style.curvature()) {
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo[7]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.curvature.size() * sizeof(float)), s.curvature.data(),
                 GL_STATIC_DRAW);
    glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(4);
  } else {
    glDisableVertexAttribArray(4); // the current value: (0, 0, 0, 1), as the CPU backend's 0
  }
  g.program = std::make_unique<Program>(vertexShader(style), fragmentShader(style));
  if (!g.lineProgram) g.lineProgram = std::make_unique<Program>(kLineVertexShader, kLineFragmentShader);
  check("upload");
}

namespace {
// The frame's steps (GlRenderer::draw).

/// styles.glsl's Uniforms and Textures, member by member (an unused one has location -1, which
/// glUniform ignores).
void setStyleUniforms(const Program& p, const shading::Scene& s, const glm::mat4& mvp, GLuint hatchTexture) {
  const glm::mat3 nm = shading::normalMatrix(s.camera.view);
  glUseProgram(p.id);
  glUniformMatrix4fv(p.at("mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
  glUniformMatrix4fv(p.at("u.modelView"), 1, GL_FALSE, glm::value_ptr(s.camera.view));
  glUniformMatrix3fv(p.at("u.normalMatrix"), 1, GL_FALSE, glm::value_ptr(nm));
  glUniform3fv(p.at("u.lightEye"), 1, glm::value_ptr(s.lightEye));
  glUniform3fv(p.at("u.diffuse"), 1, glm::value_ptr(s.diffuse));
  glUniform1i(p.at("textures.hatch"), 0);
  glUniform1i(p.at("textures.tam"), 1);
  glUniform1f(p.at("u.tamScale"), s.tamScale());
  glUniform1f(p.at("u.paperAbove"), s.paperAbove);
  if (hatchTexture) { // the report's 3D texture on unit 0, or the tonal art map on unit 1
    glActiveTexture(s.tamTexture ? GL_TEXTURE1 : GL_TEXTURE0);
    glBindTexture(s.tamTexture ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_3D, hatchTexture);
  }
}

/// Positions (and indices) streamed into `vao`'s attribute 0 for the constant-colour program.
void streamPositions(GLuint vao, GLuint vbo, const std::vector<glm::vec3>& positions) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * sizeof(glm::vec3)), positions.data(),
               GL_STREAM_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
}

void setConstantColour(const Program& lp, const glm::mat4& mvp, const glm::vec3& colour) {
  glUseProgram(lp.id);
  glUniformMatrix4fv(lp.at("mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
  glUniform3fv(lp.at("lineColour"), 1, glm::value_ptr(colour));
}

/// The clear: background colour, no primitive (0xFFFFFFFF), depth 1, every mask open.
void clearFrame(const glm::vec4& background) {
  glDepthMask(GL_TRUE);
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearBufferfv(GL_COLOR, 0, glm::value_ptr(background));
  const GLuint none[4] = {raster::kNoPrimitive, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 1, none);
  const GLfloat one = 1.0F;
  glClearBufferfv(GL_DEPTH, 0, &one);
}
} // namespace

void GlRenderer::draw(const shading::Scene& s) {
  Impl& g = *impl_;
  if (!g.program) throw Error("GlRenderer::draw before upload");
  if (!g.fbo || g.fbo->width != s.width || g.fbo->height != s.height || g.fbo->samples != s.samples) {
    g.fbo.reset(), g.resolved.reset();
    g.fbo = std::make_unique<Fbo>(s.width, s.height, s.samples);
    if (s.samples > 1) g.resolved = std::make_unique<Fbo>(s.width, s.height, 1);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo->fbo);
  glViewport(0, 0, s.width, s.height);
  glDepthRange(0.0, 1.0);
  glDisable(GL_DITHER); // GL enables dithering by default; it may perturb the unorm conversion
  if (s.samples > 1)
    glEnable(GL_MULTISAMPLE);
  else
    glDisable(GL_MULTISAMPLE);
  glDisable(GL_SAMPLE_SHADING);

  const glm::mat4 mvp = s.camera.projection * s.camera.view;
  setStyleUniforms(*g.program, s, mvp, g.tex);
  if (!s.linePoints.empty()) {
    streamPositions(g.lineVao, g.vbo[4], s.linePoints);
    setConstantColour(*g.lineProgram, mvp, s.lineColour);
  }

  // One frame: the clear, the mesh, the lines, the light's marker.
  clearFrame(s.background);
  glBindVertexArray(g.vao);
  glUseProgram(g.program->id);
  applyState(s.state);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(g.indexCount), GL_UNSIGNED_INT, nullptr);
  if (!s.linePoints.empty()) {
    glBindVertexArray(g.lineVao);
    glUseProgram(g.lineProgram->id);
    applyState(s.lineState);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(s.linePoints.size()));
  }
  if (s.marker) { // the light's sphere, in the lines' constant-colour program, with the mesh's depth test
    streamPositions(g.markerVao, g.vbo[5], s.marker->positions);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.vbo[6]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.marker->indices.size() * sizeof(std::uint32_t)),
                 s.marker->indices.data(), GL_STREAM_DRAW);
    setConstantColour(*g.lineProgram, mvp, s.marker->colour);
    raster::DrawState st = s.state;
    st.offsetFactor = st.offsetUnits = 0.0F;
    applyState(st);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(s.marker->indices.size()), GL_UNSIGNED_INT, nullptr);
  }
  if (s.samples > 1) { // the resolve, part of the frame: glBlitFramebuffer of the colour
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo->fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolved->fbo);
    const GLenum first[] = {GL_COLOR_ATTACHMENT0, GL_NONE};
    glDrawBuffers(2, first);
    glBlitFramebuffer(0, 0, s.width, s.height, 0, 0, s.width, s.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, both);
  }
  check("draw");
}

namespace {
/// A single-sampled FBO's colour, D24 depth and primitive ids, bottom row first (as the CPU
/// framebuffer stores them).
raster::Framebuffer readFbo(const Fbo& f) {
  raster::Framebuffer fb(f.width, f.height, raster::DepthFormat::D24, true);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, f.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, fb.colours().data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, f.width, f.height, GL_RED_INTEGER, GL_UNSIGNED_INT, fb.primitiveIdStorage().data());
  std::vector<float> depth(static_cast<std::size_t>(f.width) * f.height);
  glReadPixels(0, 0, f.width, f.height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  for (std::size_t i = 0; i < depth.size(); ++i) fb.depthStorage()[i] = raster::depthToD24(depth[i]);
  check("read back");
  return fb;
}
} // namespace

raster::Framebuffer GlRenderer::readBack() const {
  const Impl& g = *impl_;
  if (g.fbo->samples == 1) return readFbo(*g.fbo);
  // The colour draw() resolved; depth and primitive ids are sample 0's (readSamples draws over
  // the resolved target, so it comes second).
  std::vector<raster::Rgba8> resolved(static_cast<std::size_t>(g.fbo->width) * g.fbo->height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolved->fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, g.fbo->width, g.fbo->height, GL_RGBA, GL_UNSIGNED_BYTE, resolved.data());
  raster::Framebuffer fb = std::move(readSamples().front());
  fb.colours() = std::move(resolved);
  check("read back");
  return fb;
}

std::vector<raster::Framebuffer> GlRenderer::readSamples() const {
  Impl& g = *impl_;
  if (!g.fbo || g.fbo->samples == 1) throw Error("GlRenderer::readSamples: no multisampled frame");
  if (!g.sampleCopy) g.sampleCopy = std::make_unique<Program>(kSampleCopyVertex, kSampleCopyFragment);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolved->fbo);
  glViewport(0, 0, g.fbo->width, g.fbo->height);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glUseProgram(g.sampleCopy->id);
  const GLuint textures[] = {g.fbo->colour, g.fbo->prim, g.fbo->depth};
  for (GLuint unit = 0; unit < 3; ++unit) {
    glActiveTexture(GL_TEXTURE0 + unit + 4);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, textures[unit]);
  }
  glUniform1i(g.sampleCopy->at("colourSamples"), 4);
  glUniform1i(g.sampleCopy->at("primSamples"), 5);
  glUniform1i(g.sampleCopy->at("depthSamples"), 6);
  glBindVertexArray(g.emptyVao); // the triangle comes from gl_VertexID
  std::vector<raster::Framebuffer> out;
  for (int k = 0; k < g.fbo->samples; ++k) {
    glUniform1i(g.sampleCopy->at("s"), k);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    out.push_back(readFbo(*g.resolved));
  }
  glActiveTexture(GL_TEXTURE0);
  check("reading the samples");
  return out;
}

std::vector<std::array<float, 2>> GlRenderer::samplePositions() const {
  const Impl& g = *impl_;
  if (!g.fbo) throw Error("GlRenderer::samplePositions before a draw");
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo->fbo);
  GLint n = 0;
  glGetIntegerv(GL_SAMPLES, &n);
  std::vector<std::array<float, 2>> out;
  for (GLint k = 0; k < std::max(n, 1); ++k) {
    std::array<float, 2> p{0.5F, 0.5F};
    if (n > 0) glGetMultisamplefv(GL_SAMPLE_POSITION, static_cast<GLuint>(k), p.data());
    out.push_back(p);
  }
  check("sample positions");
  return out;
}

unsigned GlRenderer::framebuffer() const { return impl_->fbo ? impl_->fbo->fbo : 0; }

raster::Framebuffer renderGl(GlContext& /*context*/, const shading::Scene& s, GlTiming* timing) {
  GlRenderer r;
  r.upload(s);
  r.draw(s);
  glFinish();
  if (timing && timing->frames > 0) {
    std::vector<double> ms;
    for (int i = 0; i < timing->frames; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      r.draw(s);
      glFinish();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    timing->medianMs = ms[ms.size() / 2];
  }
  return r.readBack();
}

std::vector<raster::Framebuffer> renderGlSamples(GlContext& /*context*/, const shading::Scene& s) {
  GlRenderer r;
  r.upload(s);
  r.draw(s);
  return r.readSamples();
}

} // namespace nprt::reference
