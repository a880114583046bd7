// GmshSession: quiet, serialized, self-resetting use of the gmsh SDK (see the header).
#include "skewframe/io/gmsh_session.h"

#include <gmsh.h>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

std::recursive_mutex& gmsh_mutex() {
  static std::recursive_mutex m;
  return m;
}

int depth = 0;  // nesting level of sessions; guarded by gmsh_mutex()

std::vector<std::string> log_messages() {
  std::vector<std::string> log;
  gmsh::logger::get(log);
  return log;
}

// One line of plain ASCII, whatever bytes gmsh quoted from a garbage file.
std::string one_line(const std::string& s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f) ? '?' : c;
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '?')) out.pop_back();
  return out;
}

// The options a session changes, restored when gmsh was initialized elsewhere.
constexpr const char* kQuietOptions[] = {"General.Terminal", "General.Verbosity",
                                         "General.AbortOnError"};

// gmsh 4.8 has no isInitialized(), and probing with another API call before
// initialize() is not safe: its "Gmsh has not been initialized" error may end the
// process (exit(1) from inside gmsh, depending on uninitialized state). So code that
// initializes gmsh itself says so (GmshSession::set_initialized_elsewhere).
bool& initialized_elsewhere_flag() {
  static bool flag = false;  // guarded by gmsh_mutex()
  return flag;
}

bool initialized_elsewhere() { return initialized_elsewhere_flag(); }

}  // namespace

GmshSession::GmshSession() : lock_(gmsh_mutex()) {
  if (depth == 0) {
    if (initialized_elsewhere()) {
      for (const char* name : kQuietOptions) {
        double v = 0;
        gmsh::option::getNumber(name, v);
        saved_options_.push_back(v);
      }
    } else {
      gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
      owner_ = true;
    }
    // initialize() turns terminal output on and exceptions on error; we want neither:
    // an exception thrown through gmsh's readers leaves gmsh "busy" and its .geo parser
    // in a broken state, while logged errors leave it usable.
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 2);  // so that the warning below is logged
    gmsh::logger::start();
    const std::vector<std::string> log = log_messages();
    own_logger_ = log.empty() || log.back().find("already started") == std::string::npos;
    gmsh::option::setNumber("General.Verbosity", 1);  // errors only
    gmsh::option::setNumber("General.AbortOnError", 0);
  }
  ++depth;
  log_start_ = log_messages().size();
}

GmshSession::~GmshSession() {
  if (--depth > 0) return;
  try {
    if (own_logger_) gmsh::logger::stop();
    if (owner_) {
      gmsh::finalize();  // also resets every option to its default
    } else {
      for (std::size_t i = 0; i < saved_options_.size(); ++i)
        gmsh::option::setNumber(kQuietOptions[i], saved_options_[i]);
    }
  } catch (...) {
  }
}

void GmshSession::set_initialized_elsewhere(bool initialized) {
  const std::lock_guard<std::recursive_mutex> lock(gmsh_mutex());
  initialized_elsewhere_flag() = initialized;
}

std::vector<std::string> GmshSession::errors() const {
  const std::vector<std::string> log = log_messages();
  std::vector<std::string> out;
  const std::string prefix = "Error: ";
  for (std::size_t i = log_start_; i < log.size(); ++i)
    if (log[i].compare(0, prefix.size(), prefix) == 0) out.push_back(one_line(log[i].substr(prefix.size())));
  return out;
}

void GmshSession::throw_on_error(const std::string& file, const std::string& verb) const {
  if (!errors().empty()) fail(file, verb, "");
}

void GmshSession::fail(const std::string& file, const std::string& verb,
                       const std::string& fallback) const {
  const std::vector<std::string> errs = errors();
  const std::string why = errs.empty() ? one_line(fallback) : errs.front();
  throw InputError(file + ": gmsh could not " + verb + " it: " + (why.empty() ? "unknown error" : why));
}

}  // namespace skewframe
