#include "host/report_job.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "host/output_file.h"
#include "host/replay_csv.h"
#include "host/report.h"
#include "host/session_replay.h"

namespace gw::host {
namespace {

std::string GnuplotString(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
  return o + "'";
}

}  // namespace

Status WriteReportFigure(const std::string& csv, const std::string& png, const std::string& title, bool tracker) {
  std::string script;
  script += "set terminal pngcairo size 1200,1000 font 'Sans,10'\n";
  script += "set output " + GnuplotString(png) + "\n";
  script += "set datafile separator ','\n";
  script += std::string("set multiplot layout ") + (tracker ? "4" : "3") + ",1 title " + GnuplotString(title) + "\n";
  script += "set grid\nset key outside right top\nset xlabel 'time (s)'\n";
  script += "set lmargin 12\nset rmargin 24\n";
  // Truth 'deformed' as a shaded band (column 15, -1 without truth).
  script += "band(y) = (column(15) == 1) ? y : NaN\n";
  script += "set ylabel 'volume (cm^3)'\n";
  script += "plot " + GnuplotString(csv) +
            " skip 1 using 2:(band(1e6*$4)) with filledcurves y1=0 fc rgb '#e8e8e8' title 'truth: deformed', "
            "'' skip 1 using 2:($3*1e6) with lines lw 2 title 'H (hand hull)', "
            "'' skip 1 using 2:($4*1e6) with lines lw 2 title 'O (object hull)', "
            "'' skip 1 using 2:($5*1e6) with lines lw 2 title 'I = H ∩ O', "
            "'' skip 1 using 2:($6*1e6) with lines lw 1 dt 2 title 'O - I'\n";
  script += "set ylabel 'mean curvature'\n";
  script += "plot " + GnuplotString(csv) + " skip 1 using 2:7 with lines lw 2 title 'mean c = λ0/Σλ'\n";
  if (tracker) {
    // Columns 33-35 (replay_csv.h): γ(t), Γ(t), target replaced; empty where it did not run.
    script += "set ylabel 'particles'\n";
    script += "plot " + GnuplotString(csv) +
              " skip 1 using 2:33 with lines lw 2 title 'γ(t)', "
              "'' skip 1 using 2:34 with lines lw 1 dt 2 lc rgb 'red' title 'Γ(t) = μ + σ', "
              "'' skip 1 using 2:(column(35) == 1 ? column(33) : NaN) with points pt 7 ps 0.8 lc rgb 'orange' "
              "title 'target replaced'\n";
  }
  script += "set key inside left top\nset ylabel 'deformation level d(t)'\nset y2label 'FSM state'\nset y2range [-0.2:2.2]\n";
  script += "set y2tics ('undeformed' 0, 'on-hold' 1, 'deformed' 2)\nset ytics nomirror\n";
  script += "plot " + GnuplotString(csv) +
            " skip 1 using 2:8 with lines lw 2 title 'd(t)', "
            "'' skip 1 using 2:9 with lines lw 1 dt 2 lc rgb 'red' title 'threshold', "
            "'' skip 1 using 2:11 axes x1y2 with steps lw 2 lc rgb 'black' title 'FSM', "
            "'' skip 1 using 2:(strcol(13) eq '' ? NaN : column(8)) with points pt 7 ps 1.5 lc rgb 'orange' "
            "title 'event', "
            "'' skip 1 using 2:(column(15) == 1 ? 2.1 : NaN) axes x1y2 with lines lw 4 lc rgb '#999999' "
            "title 'truth: deformed'\n";
  script += "unset multiplot\n";
  FILE* gp = popen("gnuplot 2>&1", "w");
  if (gp == nullptr) return Unavailable("cannot start gnuplot (Debian package gnuplot-nox)");
  std::fwrite(script.data(), 1, script.size(), gp);
  const int rc = pclose(gp);
  if (rc == -1 || !WIFEXITED(rc) || WEXITSTATUS(rc) != 0)
    return Unavailable("gnuplot failed (exit %d) drawing %s; is gnuplot-nox installed?",
                       WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, png.c_str());
  std::ifstream check(png, std::ios::binary);
  char magic[8] = {};
  if (!check.read(magic, 8) || magic[1] != 'P' || magic[2] != 'N' || magic[3] != 'G')
    return Unavailable("gnuplot wrote no PNG to %s", png.c_str());
  return Status::Ok();
}

Status ReplayToCsv(host::SessionReplay& replay, const std::string& csv_path,
                   const std::function<void(const host::ReplayFrame&)>& also) {
  OutputFile csv;
  GW_RETURN_IF_ERROR(csv.Open(csv_path));
  csv.stream() << ReplayCsvHeader();
  GW_RETURN_IF_ERROR(replay.Run([&](const host::ReplayFrame& f) {
    csv.stream() << ReplayCsvRow(f);
    if (also) also(f);
  }));
  return csv.Commit();
}

namespace {

}  // namespace

int ReportJob(const ReportJobOptions& o) {
  Result<std::unique_ptr<host::SessionReplay>> replay = host::SessionReplay::Open(o.session, o.config);
  if (!replay.ok()) {
    std::fprintf(stderr, "graspwatch report: %s\n", replay.status().message());
    return 2;
  }
  std::string csv = o.out;
  if (csv.size() > 4 && csv.substr(csv.size() - 4) == ".png") csv.resize(csv.size() - 4);
  csv += ".csv";
  // Neither output is an input; the CSV, which the user did not name, is not replaced unasked.
  const std::string inputs[] = {o.session, o.config};
  Status s = CheckNotAnInput(o.out, inputs, "--out");
  if (s.ok()) s = CheckNotAnInput(csv, inputs, "the report's data");
  struct stat st = {};
  if (s.ok() && !o.force && ::stat(csv.c_str(), &st) == 0) {
    s = InvalidArgument("%s exists (the report's data; --force replaces it)", csv.c_str());
  }
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch report: %s\n", s.message());
    return 2;
  }
  s = ReplayToCsv(**replay, csv, nullptr);
  // The figure is drawn into a partial file and named only when gnuplot wrote a PNG.
  const std::string png_partial = o.out + ".partial-" + std::to_string(::getpid()) + ".png";
  if (s.ok()) s = WriteReportFigure(csv, png_partial, "graspwatch: " + o.session, (*replay)->config().pipeline.tracking.enabled);
  if (s.ok() && std::rename(png_partial.c_str(), o.out.c_str()) != 0) {
    s = Unavailable("cannot rename onto %s: %s", o.out.c_str(), std::strerror(errno));
  }
  std::remove(png_partial.c_str());
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch report: %s\n", s.message());
    return 1;
  }
  std::printf("wrote %s (data: %s)\n", o.out.c_str(), csv.c_str());
  return 0;
}

}  // namespace gw::host
