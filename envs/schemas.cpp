#include "envs/schemas.h"

#include <cstdio>
#include <cstdlib>

#include "compiler/diagnostics/render.h"

namespace rv::envs {

const SchemaLibrary& builtin_schemas() {
  static const SchemaLibrary library = [] {
    SchemaLibrary lib;
    for (const EmbeddedFile& f : embedded_schemas()) {
      Diagnostics diags;
      SourceFile file("envs/" + std::string(f.name) + "/schema.toml", std::string(f.text));
      std::optional<Schema> schema = parse_schema(file, diags);
      if (!schema) {
        std::fputs(render_text(diags.sorted(), &file, file.name()).c_str(), stderr);
        std::abort();
      }
      lib.add(std::move(*schema));
    }
    return lib;
  }();
  return library;
}

}  // namespace rv::envs
