#include "render/renderer.hpp"

#include <mutex>

#include "render/internal/gl_module.hpp"
#include "sim/kinematics/error.hpp"
#include "sim/kinematics/module_loader.hpp"

namespace crashreel::render {
namespace {

// Opens the GL module once per process (never closed: Mesa keeps global state).
const internal::GlModuleApi& GlModule() {
  static std::mutex mutex;
  static const internal::GlModuleApi* api = nullptr;
  std::lock_guard lock(mutex);
  if (api) return *api;
  const ModuleFile file{"the GL module", CRASHREEL_GL_MODULE_NAME, CRASHREEL_GL_MODULE_PATH,
                        "drawing needs libOSMesa; run tools/bootstrap"};
  std::string problem;
  using Entry = const internal::GlModuleApi* (*)();
  const auto entry =
      reinterpret_cast<Entry>(OpenModuleSymbol(file, kCrashreelGlModuleSymbol, &problem));
  if (!entry) throw Error(problem);
  const internal::GlModuleApi* found = entry();
  if (!found || found->version != internal::kGlModuleVersion || !found->create || !found->destroy ||
      !found->add_mesh || !found->update_mesh || !found->draw || !found->description)
    throw Error("the GL module is not from this build of crashreel (rebuild it)");
  api = found;
  return *api;
}

}  // namespace

void PreloadGlModule() {
  try {
    GlModule();
  } catch (const Error&) {
    // Left for the first Renderer, which reports it.
  }
}

struct Renderer::Impl {
  const internal::GlModuleApi* api = nullptr;
  void* renderer = nullptr;
  ~Impl() {
    if (renderer) api->destroy(renderer);
  }
};

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->api = &GlModule();
  impl_->renderer = impl_->api->create(options);
}

Renderer::~Renderer() = default;

std::size_t Renderer::AddMesh(const Mesh& mesh) {
  return impl_->api->add_mesh(impl_->renderer, mesh);
}

void Renderer::UpdateMesh(std::size_t index, const Mesh& mesh) {
  impl_->api->update_mesh(impl_->renderer, index, mesh);
}

void Renderer::Draw(const DrawList& list, Image* out) {
  impl_->api->draw(impl_->renderer, list, out);
}

std::string Renderer::Description() const { return impl_->api->description(impl_->renderer); }

}  // namespace crashreel::render
