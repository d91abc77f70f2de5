#include "pendular/io/plot_support.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <system_error>
#include <utility>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace fs = std::filesystem;

namespace {

// Okabe–Ito colours: distinguishable, also for colour-blind readers and in greyscale print.
constexpr std::array<std::string_view, 7> palette = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                     "#E69F00", "#56B4E9", "#000000"};
constexpr std::array<int, 7> point_types = {7, 5, 9, 13, 11, 15, 3};

}  // namespace

namespace plot_support {

std::string_view palette_colour(std::size_t i) {
  return palette[i % palette.size()];
}

/// A gnuplot single-quoted string literal (only '' is special inside).
std::string gp_quote(std::string_view s) {
  std::string out = "'";
  for (const char ch : s) {
    if (ch == '\'') out += '\'';
    out += ch;
  }
  return out + "'";
}

std::string gp_text(std::string_view s) {
  std::string escaped;
  for (const char ch : s) {
    if (std::string_view{"\\_^{}@&~"}.find(ch) != std::string_view::npos) escaped += '\\';
    escaped += ch;
  }
  return gp_quote(escaped);
}

}  // namespace plot_support

namespace {

/// `target` as the script (run in `dir`) should name it.
std::string relative_to(const fs::path& target, const fs::path& dir) {
  std::error_code ec;
  const fs::path rel = fs::proximate(fs::absolute(target), fs::absolute(dir), ec);
  return ec ? fs::absolute(target).string() : rel.string();
}

fs::path directory_of(const fs::path& file) {
  return file.has_parent_path() ? file.parent_path() : fs::path{"."};
}

}  // namespace

namespace plot_support {

std::string line_styles(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += fmt::format("set style line {} lc rgb '{}' lw 2 pt {} ps 1.1\n", i + 1,
                     palette[i % palette.size()], point_types[i % point_types.size()]);
  }
  return s;
}

/// The script's opening: provenance, output names, and a loop writing the PNG then the SVG with
/// whatever follows (the caller closes the loop with `close_outputs`).
std::string open_outputs(std::string_view what, const fs::path& script, const fs::path& png,
                         const fs::path& svg, int width, int height) {
  const fs::path dir = directory_of(script);
  std::string s;
  s += fmt::format("# pendular {}: {}\n", version, what);
  s += fmt::format("# Re-run it from this directory: gnuplot {}\n", script.filename().string());
  s += "# pendular sets png_out/svg_out to temporary names and renames them on success.\n";
  s += fmt::format("if (!exists('png_out')) png_out = {}\n", gp_quote(relative_to(png, dir)));
  s += fmt::format("if (!exists('svg_out')) svg_out = {}\n", gp_quote(relative_to(svg, dir)));
  s += "# pngcairo (anti-aliased) where this gnuplot has it, else libgd's png terminal\n";
  s += "# (gnuplot -e 'has_cairo = 0' forces the latter).\n";
  s += "if (!exists('has_cairo')) has_cairo = strstrt(' '.GPVAL_TERMINALS.' ', ' pngcairo ') > 0\n";
  // The size (px) and scale (fonts, lines and size together, as a higher DPI would) are
  // variables that `gnuplot -e` may set: pendular does for --plot-size and --plot-scale.
  s += fmt::format("if (!exists('plot_width')) plot_width = {}\n", width);
  s += fmt::format("if (!exists('plot_height')) plot_height = {}\n", height);
  s += "if (!exists('plot_scale')) plot_scale = 1.0\n";
  s += "plot_size = sprintf('size %d,%d', int(plot_width * plot_scale), "
       "int(plot_height * plot_scale))\n";
  s += "plot_font = sprintf(\"font 'Sans,%g'\", 11 * plot_scale)\n";
  s += "do for [pass = 1:2] {\n";
  s += "if (pass == 1) {\n";
  s += "  if (has_cairo) {\n";
  s += "    set terminal pngcairo @plot_size @plot_font enhanced linewidth plot_scale\n";
  s += "  } else {\n";
  s += "    set terminal png @plot_size @plot_font enhanced linewidth plot_scale\n";
  s += "  }\n";
  s += "  set output png_out\n";
  s += "} else {\n";
  s += "  set terminal svg @plot_size @plot_font enhanced linewidth plot_scale background rgb "
       "'white'\n";
  s += "  set output svg_out\n";
  s += "}\n";
  return s;
}

/// Solid light-grey grid lines (major ls 100, minor ls 101).
std::string grid_style(std::string_view tics) {
  return fmt::format(
      "set style line 100 lc rgb '#c8c8c8' lw 1 dt 1\n"
      "set style line 101 lc rgb '#e6e6e6' lw 1 dt 1\n"
      "set grid {} ls 100, ls 101\n",
      tics);
}

std::string close_outputs() {
  return "set output\n}\n";
}

}  // namespace plot_support

namespace {

/// Finds `program` on PATH (or checks it, if it names a path).
std::optional<fs::path> find_program(const std::string& program) {
  if (program.empty()) return std::nullopt;
  if (program.find('/') != std::string::npos) {
    if (::access(program.c_str(), X_OK) == 0) return fs::path{program};
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::string_view rest = path != nullptr ? path : "/usr/bin:/bin";
  while (true) {
    const auto colon = rest.find(':');
    const std::string_view entry = rest.substr(0, colon);
    const fs::path candidate = fs::path{entry.empty() ? "." : std::string{entry}} / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return std::nullopt;
}

/// Runs `gnuplot -e SETUP SCRIPT` in the script's directory; throws RuntimeFailure with gnuplot's
/// output if it cannot be run or fails.
void run_gnuplot(const PlotOptions& options, const fs::path& script, const std::string& setup) {
  const auto program = find_program(options.gnuplot);
  if (!program) {
    throw RuntimeFailure(fmt::format(
        "cannot plot: '{}' not found on PATH (install gnuplot, e.g. `apt-get install "
        "gnuplot-nox`); the script {} and its data are written, run it with gnuplot later",
        options.gnuplot, script.string()));
  }
  const std::string dir = directory_of(script).string();
  const std::string name = script.filename().string();
  std::array<int, 2> fds{};
  if (::pipe(fds.data()) != 0)
    throw RuntimeFailure(fmt::format("cannot run gnuplot: pipe: {}", std::strerror(errno)));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw RuntimeFailure(fmt::format("cannot run gnuplot: fork: {}", std::strerror(errno)));
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    ::close(fds[0]);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[1]);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    std::array<const char*, 5> argv = {program->c_str(), "-e", setup.c_str(), name.c_str(),
                                       nullptr};
    ::execv(program->c_str(), const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string output;
  std::array<char, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(fds[0], buf.data(), buf.size());
    if (n > 0) {
      output.append(buf.data(), static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::string why = WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                                      : std::string{"killed by a signal"};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 126) why = "cannot enter " + dir;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) why = "cannot execute " + program->string();
  while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
  throw RuntimeFailure(fmt::format("gnuplot failed on {} ({}){}{}", script.string(), why,
                                   output.empty() ? "" : ":\n", output));
}

}  // namespace

namespace plot_support {

/// Writes the script and data, runs gnuplot writing the images under temporary names, then
/// renames them into place.
void render(const PlotOptions& options, const PlotFiles& files, const std::string& script_text,
            const std::string& data_text) {
  for (const fs::path& p : {files.png, files.svg}) create_output_directory(directory_of(p));
  write_file_atomically(files.data, data_text);
  write_file_atomically(files.script, script_text);
  const fs::path dir = directory_of(files.script);
  // Hidden temporaries beside the targets, as write_file_atomically names them.
  const auto temporary = [](const fs::path& p) {
    return directory_of(p) / fmt::format(".{}.tmp.{}", p.filename().string(), ::getpid());
  };
  const fs::path png_tmp = temporary(files.png);
  const fs::path svg_tmp = temporary(files.svg);
  const auto cleanup = [&] {
    std::error_code ec;
    fs::remove(png_tmp, ec);
    fs::remove(svg_tmp, ec);
  };
  try {
    std::string settings =
        fmt::format("png_out = {}; svg_out = {}", gp_quote(relative_to(png_tmp, dir)),
                    gp_quote(relative_to(svg_tmp, dir)));
    if (options.width > 0 && options.height > 0)
      settings += fmt::format("; plot_width = {}; plot_height = {}", options.width, options.height);
    if (options.scale != 1.0) settings += fmt::format("; plot_scale = {}", options.scale);
    run_gnuplot(options, files.script, settings);
    const std::array<std::pair<fs::path, fs::path>, 2> outputs = {std::pair{png_tmp, files.png},
                                                                  std::pair{svg_tmp, files.svg}};
    for (const auto& [tmp, final_path] : outputs) {
      std::error_code ec;
      if (!fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0) {
        throw RuntimeFailure(fmt::format("gnuplot ran {} but wrote no {}", files.script.string(),
                                         final_path.string()));
      }
      fs::rename(tmp, final_path, ec);
      if (ec) {
        throw RuntimeFailure(fmt::format("cannot write {}: {}", final_path.string(), ec.message()));
      }
    }
  } catch (...) {
    cleanup();
    throw;
  }
}

PlotFiles files_for(const fs::path& png, const fs::path& svg) {
  PlotFiles f;
  f.png = png;
  f.svg = svg;
  f.script = fs::path{png}.replace_extension(".gp");
  f.data = fs::path{png}.replace_extension(".dat");
  return f;
}

/// Keeps at most `limit` of the indices [begin, end), evenly strided, always the last.
void decimate(std::vector<std::size_t>& keep, std::size_t begin, std::size_t end,
              std::size_t limit) {
  if (end <= begin) return;
  const std::size_t n = end - begin;
  const std::size_t stride = std::max<std::size_t>(1, (n + limit - 1) / limit);
  for (std::size_t i = begin; i < end; i += stride) keep.push_back(i);
  if (keep.back() != end - 1) keep.push_back(end - 1);
}

/// The 1-2-5 values within [lo, hi], for labelled tics on a log axis.
std::vector<std::string> log_tics(double lo, double hi) {
  std::vector<std::string> tics;
  for (int decade = static_cast<int>(std::floor(std::log10(lo))) - 1;
       decade <= static_cast<int>(std::ceil(std::log10(hi))); ++decade) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double v = mantissa * std::pow(10.0, decade);
      if (v >= lo && v <= hi) tics.push_back(fmt::format("{:g}", v));
    }
  }
  return tics;
}

}  // namespace plot_support

bool gnuplot_available(const std::string& program) {
  return find_program(program).has_value();
}

}  // namespace pendular
