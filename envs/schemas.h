// The schemas of the environments revolvec ships, compiled into the binary
// (from envs/<name>/schema.toml), so `revolvec check reward.rv` resolves the
// environment a program names without any flag or install step.
#pragma once

#include <span>

#include "compiler/schema/schema.h"
#include "compiler/support/embedded_file.h"

namespace rv::envs {

// The raw schema files, keyed by environment name.
std::span<const EmbeddedFile> embedded_schemas();

// Every shipped schema, parsed. The schemas are tested to parse; a failure
// here is a build defect and aborts with the diagnostics on stderr.
const SchemaLibrary& builtin_schemas();

}  // namespace rv::envs
