// OSMesa back end. libOSMesa exports the GL entry points itself (linked alone, never with
// libGL); GL_GLEXT_PROTOTYPES is set by the build.
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "render/edge_aa.hpp"
#include "render/internal/gl_module.hpp"
#include "render/renderer.hpp"
#include "render/shading.hpp"
#include "sim/kinematics/error.hpp"

namespace crashreel::render {
namespace {

// The renderer the module makes for render::Renderer (render/renderer.cpp) through GlModuleApi.
class GlRenderer {
 public:
  explicit GlRenderer(const RendererOptions& options);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;
  std::size_t AddMesh(const Mesh& mesh);
  void UpdateMesh(std::size_t index, const Mesh& mesh);
  void Draw(const DrawList& list, Image* out);
  std::string Description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

constexpr const char* kSurfaceVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_mvp;
uniform mat3 u_normal_eye;
out vec3 v_normal;
void main() {
  v_normal = u_normal_eye * a_normal;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

// Two-sided: the normal is turned towards the viewer, so CAD faces of either winding light
// alike. A key light from the upper left of the camera, a weaker fill from the lower right.
constexpr const char* kSurfaceFragment = R"(#version 330 core
in vec3 v_normal;
uniform vec3 u_color;
uniform int u_unlit;
uniform int u_face_viewer;
uniform float u_alpha;
out vec4 frag_color;
void main() {
  if (u_unlit != 0) { frag_color = vec4(u_color, u_alpha); return; }
  vec3 n = normalize(v_normal);
  // Meshes: the normal of the face the winding shows. Bands (webbing, seen from either side):
  // the side of the normal that faces the viewer.
  if (u_face_viewer != 0) { if (n.z < 0.0) n = -n; } else if (!gl_FrontFacing) n = -n;
  const vec3 key = normalize(vec3(-0.45, 0.6, 1.0));
  const vec3 fill = normalize(vec3(0.6, -0.4, 0.8));
  float diffuse = 0.68 * max(dot(n, key), 0.0) + 0.22 * max(dot(n, fill), 0.0);
  vec3 h = normalize(key + vec3(0.0, 0.0, 1.0));
  // s^40 as s^32 * s^8 by squaring: llvmpipe's pow (exp2 of log2, both polynomials) cost
  // 2.6 ms a 720p frame of Job A; the product differs by float rounding only.
  float s1 = max(dot(n, h), 0.0), s2 = s1 * s1, s4 = s2 * s2, s8 = s4 * s4;
  float s32 = (s8 * s8) * (s8 * s8);
  float specular = 0.18 * s32 * s8;
  vec3 c = u_color * (0.22 + diffuse) + vec3(specular);
  frag_color = vec4(min(c, vec3(1.0)), u_alpha);
}
)";

constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_position, 1.0); }
)";

constexpr const char* kLineFragment = R"(#version 330 core
uniform vec3 u_color;
out vec4 frag_color;
void main() { frag_color = vec4(u_color, 1.0); }
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw Error(std::string("internal: shader compile failed: ") + log);
  }
  return shader;
}

GLuint Link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex), fs = Compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw Error(std::string("internal: shader link failed: ") + log);
  }
  return program;
}

struct GpuMesh {
  GLuint surface_vao = 0, surface_vbo = 0, surface_ebo = 0;
  GLsizei corners = 0;  // triangle indices
  GLuint line_vao = 0, line_vbo = 0, line_ebo = 0;
  GLsizei edge_count = 0;  // indices of face outline edges, first in the element buffer
  GLsizei line_count = 0;  // indices of free lines, after them
  Closure closure = Closure::kOpen;
};

struct GlRenderer::Impl {
  RendererOptions options;
  OSMesaContext context = nullptr;
  // Frames are drawn into OSMesa's own framebuffer and copied by glFinish straight into the
  // caller's Image (OSMESA_Y_UP off: rows top-down), the only copy. This buffer is what the
  // context points at between frames; never touched, so never paged in.
  std::unique_ptr<std::uint8_t[]> idle_buffer;
  GLuint surface_program = 0, line_program = 0;
  GLint s_mvp = -1, s_normal = -1, s_color = -1, s_unlit = -1, s_face_viewer = -1, s_alpha = -1,
        l_mvp = -1, l_color = -1;
  float line_width = 1;
  float max_line_width = 1;
  GLuint poly_vao = 0, poly_vbo = 0;  // polylines (traces), streamed each frame
  GLuint band_vao = 0, band_vbo = 0;  // bands (belts): position and normal, streamed each frame
  std::vector<GpuMesh> meshes;
  EdgeSmoother smoother;

  void MakeCurrent(void* buffer) {
    if (!OSMesaMakeCurrent(context, buffer, GL_UNSIGNED_BYTE, options.width, options.height))
      throw Error("cannot make the OSMesa context current");
    OSMesaPixelStore(OSMESA_Y_UP, 0);
  }
  void MakeCurrent() { MakeCurrent(idle_buffer.get()); }
  // Here rather than in ~GlRenderer, so that a constructor that throws does not leak it.
  ~Impl() {
    if (context) OSMesaDestroyContext(context);
  }
};

GlRenderer::GlRenderer(const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  CRASHREEL_ASSERT(options.width > 0 && options.height > 0);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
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
  m.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!m.context) throw Error("cannot create an OSMesa OpenGL 3.3 core context");
  m.idle_buffer.reset(
      new std::uint8_t[static_cast<std::size_t>(options.width) * options.height * 4]);
  m.MakeCurrent();
  GLint max_size[2] = {0, 0};  // width, height
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_size);
  if (options.width > max_size[0] || options.height > max_size[1])
    throw Error("cannot draw frames of " + std::to_string(options.width) + "x" +
                std::to_string(options.height) + " pixels: this OpenGL draws at most " +
                std::to_string(max_size[0]) + "x" + std::to_string(max_size[1]));

  m.surface_program = Link(kSurfaceVertex, kSurfaceFragment);
  m.s_mvp = glGetUniformLocation(m.surface_program, "u_mvp");
  m.s_normal = glGetUniformLocation(m.surface_program, "u_normal_eye");
  m.s_color = glGetUniformLocation(m.surface_program, "u_color");
  m.s_unlit = glGetUniformLocation(m.surface_program, "u_unlit");
  m.s_face_viewer = glGetUniformLocation(m.surface_program, "u_face_viewer");
  m.s_alpha = glGetUniformLocation(m.surface_program, "u_alpha");
  m.line_program = Link(kLineVertex, kLineFragment);
  m.l_mvp = glGetUniformLocation(m.line_program, "u_mvp");
  m.l_color = glGetUniformLocation(m.line_program, "u_color");

  // Lines one pixel wide at 720p, proportionally wider above, within what the driver offers.
  GLfloat range[2] = {1, 1};
  glGetFloatv(options.antialias ? GL_SMOOTH_LINE_WIDTH_RANGE : GL_ALIASED_LINE_WIDTH_RANGE, range);
  const float width =
      std::max(1.0f, std::round(2.0f * static_cast<float>(options.height) / 720.0f) / 2);
  m.max_line_width = std::max(1.0f, range[1]);
  m.line_width = std::min(width, m.max_line_width);
  glGenVertexArrays(1, &m.poly_vao);
  glBindVertexArray(m.poly_vao);
  glGenBuffers(1, &m.poly_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.poly_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glGenVertexArrays(1, &m.band_vao);
  glBindVertexArray(m.band_vao);
  glGenBuffers(1, &m.band_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.band_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
}

GlRenderer::~GlRenderer() = default;

std::string GlRenderer::Description() const {
  impl_->MakeCurrent();
  auto text = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s ? s : "?");
  };
  return text(GL_RENDERER) + ", OpenGL " + text(GL_VERSION);
}

std::size_t GlRenderer::AddMesh(const Mesh& mesh) {
  Impl& m = *impl_;
  m.meshes.emplace_back();
  UpdateMesh(m.meshes.size() - 1, mesh);
  return m.meshes.size() - 1;
}

void GlRenderer::UpdateMesh(std::size_t index, const Mesh& mesh) {
  Impl& m = *impl_;
  m.MakeCurrent();
  const ShadingMesh s = PrepareShading(mesh);
  GpuMesh& g = m.meshes.at(index);
  g.closure = s.closure;
  // Buffers made on first use, refilled after (a deformable mesh every frame).
  const bool fresh = g.surface_vao == 0;
  const GLenum usage = fresh ? GL_STATIC_DRAW : GL_STREAM_DRAW;
  if (fresh) glGenVertexArrays(1, &g.surface_vao);
  glBindVertexArray(g.surface_vao);
  if (fresh) glGenBuffers(1, &g.surface_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.surface_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.vertices.size() * sizeof(ShadingVertex)),
               s.vertices.data(), usage);
  if (fresh) glGenBuffers(1, &g.surface_ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.surface_ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.triangle_indices.size() * 4),
               s.triangle_indices.data(), usage);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ShadingVertex),
                        reinterpret_cast<void*>(offsetof(ShadingVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ShadingVertex),
                        reinterpret_cast<void*>(offsetof(ShadingVertex, normal)));
  g.corners = static_cast<GLsizei>(s.triangle_indices.size());

  std::vector<std::uint32_t> indices = s.edge_indices;
  indices.insert(indices.end(), s.line_indices.begin(), s.line_indices.end());
  if (fresh) glGenVertexArrays(1, &g.line_vao);
  glBindVertexArray(g.line_vao);
  if (fresh) glGenBuffers(1, &g.line_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.points.size() * sizeof(s.points[0])),
               s.points.data(), usage);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(s.points[0]), nullptr);
  if (fresh) glGenBuffers(1, &g.line_ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.line_ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4), indices.data(),
               usage);
  g.edge_count = static_cast<GLsizei>(s.edge_indices.size());
  g.line_count = static_cast<GLsizei>(s.line_indices.size());
  glBindVertexArray(0);
}

void GlRenderer::Draw(const DrawList& list, Image* out) {
  Impl& m = *impl_;
  const int w = m.options.width, h = m.options.height;
  // A frame of the right size is drawn over as it is (no clearing of the caller's memory).
  if (out->width != w || out->height != h ||
      out->rgba.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)
    *out = Image(w, h);
  m.MakeCurrent(out->rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  const Eigen::Vector3f& bg = list.style.background;
  glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  glDepthMask(GL_TRUE);  // the last frame's lines left it off; glClear obeys it
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  glDisable(GL_LINE_SMOOTH);
  glFrontFace(GL_CCW);
  glLineWidth(m.line_width);

  const Eigen::Matrix4f view = ViewMatrix(list.camera);
  const Eigen::Matrix4f projection =
      ProjectionMatrix(list.camera, static_cast<double>(w) / static_cast<double>(h));
  const Mode mode = list.style.mode;

  const DrawStages stages = m.options.stages;
  // Flat colour: hidden-line faces in the background colour, or the benchmark's kUnlit stage.
  // Opaque items first; translucent ones (ghosts) after them, farthest first, blended over
  // what is drawn without writing depth (sorted per item, not per triangle: ghosts are convex
  // segments that seldom interpenetrate, and a closed mesh shows only its front faces).
  std::vector<const DrawItem*> opaque, translucent;
  for (const DrawItem& item : list.items) (item.alpha < 1 ? translucent : opaque).push_back(&item);
  std::sort(translucent.begin(), translucent.end(), [&](const DrawItem* a, const DrawItem* b) {
    return (view * a->model).col(3).z() < (view * b->model).col(3).z();  // eye looks down -z
  });
  // Opaque items nearest first, so that llvmpipe's early depth test rejects what they hide
  // before it is shaded (the picture is the same: depth-tested, whatever the order).
  std::stable_sort(opaque.begin(), opaque.end(), [&](const DrawItem* a, const DrawItem* b) {
    return (view * a->model).col(3).z() > (view * b->model).col(3).z();
  });
  auto draw_surfaces = [&](bool background, const std::vector<const DrawItem*>& items) {
    const bool unlit = background || stages == DrawStages::kUnlit;
    glUseProgram(m.surface_program);
    glUniform1i(m.s_unlit, unlit ? 1 : 0);
    for (const DrawItem* item_ptr : items) {
      const DrawItem& item = *item_ptr;
      const GpuMesh& g = m.meshes.at(item.mesh);
      if (g.corners == 0 || item.decoration) continue;
      glUniform1f(m.s_alpha, background ? 1.0f : item.alpha);
      const Eigen::Matrix4f mv = view * item.model;
      const Eigen::Matrix4f mvp = projection * mv;
      const Eigen::Matrix3f normal = mv.topLeftCorner<3, 3>();  // rigid: rotation only
      // A closed mesh shows only the faces wound towards the viewer; a mirroring transform
      // (negative determinant) turns its winding round.
      if (g.closure == Closure::kOpen) {
        glDisable(GL_CULL_FACE);
      } else {
        const bool outward = (g.closure == Closure::kOutward) == (normal.determinant() > 0);
        glEnable(GL_CULL_FACE);
        glCullFace(outward ? GL_BACK : GL_FRONT);
      }
      glUniformMatrix4fv(m.s_mvp, 1, GL_FALSE, mvp.data());
      glUniformMatrix3fv(m.s_normal, 1, GL_FALSE, normal.data());
      const Eigen::Vector3f c = background ? bg : item.color;
      glUniform3f(m.s_color, c.x(), c.y(), c.z());
      glBindVertexArray(g.surface_vao);
      glDrawElements(GL_TRIANGLES, g.corners, GL_UNSIGNED_INT, nullptr);
    }
    glDisable(GL_CULL_FACE);
  };
  // Face edges (wireframe, hidden-line) and free lines (every mode). Anti-aliased, lines carry
  // their own coverage (GL_LINE_SMOOTH, blended) and leave alpha 0 where they drew, so that
  // the edge smoothing after them leaves their pixels alone.
  auto draw_lines = [&](bool with_edges) {
    glUseProgram(m.line_program);
    if (m.options.antialias) {
      glEnable(GL_LINE_SMOOTH);
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ZERO);
      glDepthMask(GL_FALSE);  // blended: crossing lines both show, whichever came first
    }
    for (const DrawItem& item : list.items) {
      const GpuMesh& g = m.meshes.at(item.mesh);
      const bool edges = with_edges || item.decoration;
      const GLsizei first = edges ? 0 : g.edge_count;
      const GLsizei count = (edges ? g.edge_count : 0) + g.line_count;
      if (count == 0) continue;
      const Eigen::Matrix4f mvp = projection * view * item.model;
      glUniformMatrix4fv(m.l_mvp, 1, GL_FALSE, mvp.data());
      const Eigen::Vector3f& c = item.line_color;
      glUniform3f(m.l_color, c.x(), c.y(), c.z());
      glBindVertexArray(g.line_vao);
      glDrawElements(GL_LINES, count, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(first) * 4));
    }
  };

  // Bands (belts' webbing): lit like the surfaces, both faces, streamed as triangle strips.
  auto draw_bands = [&]() {
    if (list.bands.empty()) return;
    glUseProgram(m.surface_program);
    glUniform1i(m.s_unlit, stages == DrawStages::kUnlit ? 1 : 0);
    glUniform1i(m.s_face_viewer, 1);
    glUniform1f(m.s_alpha, 1.0f);
    const Eigen::Matrix4f mvp = projection * view;
    const Eigen::Matrix3f normal = view.topLeftCorner<3, 3>();
    glUniformMatrix4fv(m.s_mvp, 1, GL_FALSE, mvp.data());
    glUniformMatrix3fv(m.s_normal, 1, GL_FALSE, normal.data());
    glBindVertexArray(m.band_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.band_vbo);
    std::vector<float> vertices;
    for (const Band& band : list.bands) {
      if (band.positions.size() < 4 || band.normals.size() != band.positions.size()) continue;
      vertices.clear();
      for (std::size_t i = 0; i < band.positions.size(); ++i) {
        vertices.insert(vertices.end(), band.positions[i].data(), band.positions[i].data() + 3);
        vertices.insert(vertices.end(), band.normals[i].data(), band.normals[i].data() + 3);
      }
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                   vertices.data(), GL_STREAM_DRAW);
      glUniform3f(m.s_color, band.color.x(), band.color.y(), band.color.z());
      glDrawArrays(GL_TRIANGLE_STRIP, 0, static_cast<GLsizei>(band.positions.size()));
    }
    glUniform1i(m.s_face_viewer, 0);
  };

  // Polylines (traces) over the surfaces, depth-tested, in their own width; arrows (forces)
  // over everything.
  std::vector<Polyline> arrow_lines;
  for (const Arrow& arrow : list.arrows) {
    for (Polyline& line : ArrowLines(arrow, list.camera)) arrow_lines.push_back(std::move(line));
    if (arrow.dent.size() >= 2) arrow_lines.push_back({arrow.dent, kDentColor, 2.5f});
  }
  auto draw_polylines = [&](const std::vector<Polyline>& polylines) {
    if (polylines.empty()) return;
    glUseProgram(m.line_program);
    if (m.options.antialias) {
      glEnable(GL_LINE_SMOOTH);
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ZERO);
      glDepthMask(GL_FALSE);
    }
    const Eigen::Matrix4f mvp = projection * view;
    glUniformMatrix4fv(m.l_mvp, 1, GL_FALSE, mvp.data());
    glBindVertexArray(m.poly_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.poly_vbo);
    const float scale = static_cast<float>(h) / 720.0f;
    for (const Polyline& line : polylines) {
      if (line.points.size() < 2) continue;
      glBufferData(GL_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(line.points.size() * sizeof(Eigen::Vector3f)),
                   line.points.data(), GL_STREAM_DRAW);
      glUniform3f(m.l_color, line.color.x(), line.color.y(), line.color.z());
      glLineWidth(std::clamp(line.width * scale, 1.0f, m.max_line_width));
      glDrawArrays(GL_LINE_STRIP, 0, static_cast<GLsizei>(line.points.size()));
    }
    glLineWidth(m.line_width);
  };

  if (stages == DrawStages::kGeometry) glEnable(GL_RASTERIZER_DISCARD);
  if (stages != DrawStages::kClearAndCopy) switch (mode) {
      case Mode::kShaded:
        draw_surfaces(false, opaque);
        draw_bands();
        draw_lines(false);
        if (!translucent.empty()) {
          glEnable(GL_BLEND);
          // Colour blended; alpha kept (the edge smoothing reads it as the line marks).
          glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
          glDepthMask(GL_FALSE);
          draw_surfaces(false, translucent);
          glDepthMask(GL_TRUE);
          glDisable(GL_BLEND);
        }
        break;
      case Mode::kWireframe:
        draw_lines(true);
        break;
      case Mode::kHiddenLine:
        // Faces in the background colour fill the depth buffer, pushed back a little so the
        // edges lying on them win the depth test.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 1.0f);
        draw_surfaces(true, opaque);
        glDisable(GL_POLYGON_OFFSET_FILL);
        draw_lines(true);
        break;
    }
  if (stages != DrawStages::kClearAndCopy) {
    draw_polylines(list.polylines);
    if (!arrow_lines.empty()) {
      glDisable(GL_DEPTH_TEST);
      draw_polylines(arrow_lines);
      glEnable(GL_DEPTH_TEST);
    }
  }
  glBindVertexArray(0);
  glDisable(GL_RASTERIZER_DISCARD);
  glFinish();  // OSMesa copies the frame into `out` here
  if (m.options.antialias && stages == DrawStages::kAll) {
    m.smoother.Apply(out);
  } else if (m.options.antialias) {
    for (std::size_t i = 3; i < out->rgba.size(); i += 4) out->rgba[i] = 255;  // line marks
  }
}

}  // namespace
}  // namespace crashreel::render

extern "C" __attribute__((visibility("default"))) const crashreel::render::internal::GlModuleApi*
crashreel_gl_module() {
  using crashreel::render::GlRenderer;
  static const crashreel::render::internal::GlModuleApi api = [] {
    crashreel::render::internal::GlModuleApi a;
    a.version = crashreel::render::internal::kGlModuleVersion;
    a.create = [](const crashreel::render::RendererOptions& options) -> void* {
      return new GlRenderer(options);
    };
    a.destroy = [](void* r) { delete static_cast<GlRenderer*>(r); };
    a.add_mesh = [](void* r, const crashreel::Mesh& mesh) {
      return static_cast<GlRenderer*>(r)->AddMesh(mesh);
    };
    a.update_mesh = [](void* r, std::size_t index, const crashreel::Mesh& mesh) {
      static_cast<GlRenderer*>(r)->UpdateMesh(index, mesh);
    };
    a.draw = [](void* r, const crashreel::render::DrawList& list, crashreel::Image* out) {
      static_cast<GlRenderer*>(r)->Draw(list, out);
    };
    a.description = [](void* r) { return static_cast<GlRenderer*>(r)->Description(); };
    return a;
  }();
  return &api;
}
