// `revolvec import reward.py [--task T | --schema S] [-o out.rv]`: a Python
// reward function (the numpy/torch style of Eureka, Text2Reward and REvolve)
// as a reward program.
//
// The translation itself is python/revolvec/importer.py, which reads Python
// with Python's own `ast` module: this file embeds it, runs it with
// /usr/bin/python3 (or $REVOLVEC_PYTHON) in a child process, renders what it
// could not translate against the Python file (RV6xxx), then checks the
// program it wrote with the front end against the task's schema before
// writing it, so an import that succeeds always gives a program that checks.
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/support/embedded_file.h"
#include "compiler/types/type.h"
#include "envs/schemas.h"

extern char** environ;

namespace rv::cli {

std::span<const EmbeddedFile> embedded_importer();

namespace {

struct ChildOutput {
  int status = -1;
  std::string out, err;
};

// The importer script's text, embedded at build time.
std::string_view importer_script() {
  for (const EmbeddedFile& f : embedded_importer()) {
    if (f.name == "importer.py") return f.text;
  }
  return {};
}

// Reads the child's stdout and stderr until both close (poll, so that a
// full stderr pipe cannot block a child that is still writing stdout).
void drain(int out_fd, int err_fd, ChildOutput& result) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_count = 2;
  char buffer[8192];
  while (open_count > 0) {
    if (poll(fds, 2, -1) < 0 && errno != EINTR) break;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_count;
      }
    }
  }
}

// Runs `python - args...` with the script on its stdin. Returns nullopt
// with `error` set when Python cannot be started.
std::optional<ChildOutput> run_python(const std::string& python, const std::vector<std::string>& args,
                                      std::string_view script, std::string& error) {
  int in[2], out[2], err[2];
  if (pipe(in) != 0 || pipe(out) != 0 || pipe(err) != 0) {
    error = std::strerror(errno);
    return std::nullopt;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);
  for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<std::string> argv_text{python, "-"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int rc = posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in[0]);
  close(out[1]);
  close(err[1]);
  if (rc != 0) {
    error = std::strerror(rc);
    for (int fd : {in[1], out[0], err[0]}) close(fd);
    return std::nullopt;
  }
  // Python reads the whole script before it runs it, so writing it all
  // first cannot deadlock against the output pipes.
  std::size_t written = 0;
  while (written < script.size()) {
    ssize_t n = write(in[1], script.data() + written, script.size() - written);
    if (n <= 0 && errno != EINTR) break;
    if (n > 0) written += static_cast<std::size_t>(n);
  }
  close(in[1]);
  ChildOutput result;
  drain(out[0], err[0], result);
  int status = 0;
  waitpid(pid, &status, 0);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return result;
}

// The schemas the importer may map parameters to, as its JSON input.
nlohmann::json schemas_json(const std::vector<const Schema*>& schemas) {
  nlohmann::json list = nlohmann::json::array();
  for (const Schema* s : schemas) {
    nlohmann::json vars = nlohmann::json::array();
    for (const std::string& name : s->names()) {
      vars.push_back({{"name", name}, {"type", to_string(s->find(name)->type)}});
    }
    list.push_back({{"env", s->name}, {"variables", vars}});
  }
  return {{"schemas", list}};
}

// The importer's diagnostics as revolvec diagnostics on the Python file.
Diagnostics python_diagnostics(const nlohmann::json& list) {
  Diagnostics diags;
  for (const nlohmann::json& d : list) {
    uint32_t line = d.value("line", 1u), column = d.value("column", 1u);
    SourceSpan span{line, column, line, d.value("end_column", column + 1)};
    Diagnostic& diag = diags.error(d.value("code", "RV6009"), span, d.value("message", ""));
    std::string help = d.value("help", "");
    if (!help.empty()) diag.help(help);
  }
  return diags;
}

std::string reward_name(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  if (stem.empty() || std::isdigit(static_cast<unsigned char>(stem[0]))) stem = "r_" + stem;
  return stem;
}

bool read_text(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) return false;
  std::stringstream all;
  all << in.rdbuf();
  text = all.str();
  return true;
}

// The schemas to map to (--schema, --task or every built-in one) and the
// front end options that check the result against the same.
struct Target {
  std::optional<Schema> own;
  const SchemaLibrary* library = nullptr;
  FrontendOptions options;
  std::vector<const Schema*> candidates;
};

bool resolve_target(const ImportArgs& args, Target& target, bool color) {
  target.options.lint = false;
  if (args.schema) {
    Diagnostics d;
    std::optional<SourceFile> f = load_source(*args.schema, d);
    if (f) target.own = parse_schema(*f, d);
    if (!target.own) {
      std::cerr << render_text(d.sorted(), f ? &*f : nullptr, *args.schema, {color});
      return false;
    }
    target.options.schema_override = &*target.own;
    target.candidates.push_back(&*target.own);
  }
  target.library = task_schemas_or_report(args.task, target.options.env_override);
  if (!target.library) return false;
  if (target.candidates.empty()) {
    if (target.options.env_override) {
      target.candidates.push_back(target.library->find(*target.options.env_override));
    } else {
      for (const Schema& s : target.library->all()) target.candidates.push_back(&s);
    }
  }
  return true;
}

// Checks the program the importer wrote; prints its errors (an importer bug).
bool check_translation(const std::string& rv, const std::string& name, const Target& target, bool color) {
  FrontendResult r = check_text(name, rv, *target.library, target.options);
  if (r.ok()) return true;
  std::cerr << "revolvec import: the translation does not check (please report this):\n"
            << render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, name, {color});
  return false;
}

// Where one file's program goes: -o FILE, DIR/<stem>.rv for -o DIR, or stdout.
std::optional<std::string> output_path(const ImportArgs& args, const std::string& file) {
  if (!args.output) return std::nullopt;
  if (args.files.size() == 1 && !std::filesystem::is_directory(*args.output)) return args.output;
  return (std::filesystem::path(*args.output) / (reward_name(file) + ".rv")).string();
}

// One Python file: translate, render the importer's diagnostics, check, write.
int import_file(const ImportArgs& args, const std::string& file, const Target& target, bool color) {
  std::string source;
  if (!read_text(file, source)) {
    std::cerr << "revolvec import: cannot read " << file << "\n";
    return 2;
  }
  const char* env_python = std::getenv("REVOLVEC_PYTHON");
  std::string python = env_python && *env_python ? env_python : "/usr/bin/python3";
  std::string error;
  std::vector<std::string> script_args{file, "--schema-json", schemas_json(target.candidates).dump(), "--name",
                                       reward_name(file)};
  std::optional<ChildOutput> child = run_python(python, script_args, importer_script(), error);
  if (!child) {
    std::cerr << "revolvec import: cannot run Python (" << python << "): " << error
              << "\n  the importer needs Python 3.9 or newer; set REVOLVEC_PYTHON to its path\n";
    return 2;
  }
  nlohmann::json result = nlohmann::json::parse(child->out, nullptr, false);
  if (child->status != 0 || result.is_discarded() || !result.is_object()) {
    std::cerr << "revolvec import: the importer failed (" << python << ", exit " << child->status << ")\n"
              << child->err;
    return 2;
  }
  Diagnostics diags = python_diagnostics(result.value("diagnostics", nlohmann::json::array()));
  if (diags.has_errors() || !result["rv"].is_string()) {
    SourceFile python_file(file, source);
    std::cerr << render_text(diags.sorted(), &python_file, file, {color});
    std::size_t n = diags.error_count();
    std::cerr << file << ": " << n << (n == 1 ? " error" : " errors") << ", nothing written\n";
    return 1;
  }
  std::string rv = result["rv"].get<std::string>();
  std::optional<std::string> out_path = output_path(args, file);
  if (!check_translation(rv, out_path.value_or(reward_name(file) + ".rv"), target, color)) return 1;
  if (!out_path) {
    std::cout << rv;
    return 0;
  }
  std::ofstream out(*out_path, std::ios::binary);
  if (!(out << rv)) {
    std::cerr << "revolvec import: cannot write " << *out_path << "\n";
    return 2;
  }
  std::cerr << file << ": imported as " << *out_path << "\n";
  return 0;
}

}  // namespace

int run_import(const ImportArgs& args) {
  bool color = use_color(args.color, true);
  Target target;
  if (!resolve_target(args, target, color)) return 2;
  if (args.files.size() > 1 && args.output && !std::filesystem::is_directory(*args.output)) {
    std::cerr << "revolvec import: with several files, -o names an existing folder\n";
    return 2;
  }
  int status = 0;
  for (const std::string& file : args.files) status = std::max(status, import_file(args, file, target, color));
  return status;
}

}  // namespace rv::cli
