#include "host/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gw::host {
namespace {

std::string Num(double v, const char* fmt = "%.3f") {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

std::string Cell(double v) { return std::isfinite(v) ? Num(v) : "  -  "; }

std::string Quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string PooledJson(const PooledScore& p) {
  std::string j = "{";
  j += "\"sessions\": " + std::to_string(p.sessions);
  j += ", \"sensitivity\": " + Num(p.confusion.sensitivity());
  j += ", \"specificity\": " + Num(p.confusion.specificity());
  j += ", \"accuracy\": " + Num(p.confusion.accuracy());
  j += ", \"tp\": " + std::to_string(p.confusion.tp) + ", \"tn\": " + std::to_string(p.confusion.tn) +
       ", \"fp\": " + std::to_string(p.confusion.fp) + ", \"fn\": " + std::to_string(p.confusion.fn);
  j += ", \"onset_latency_frames\": " + (p.onset_sessions ? Num(p.onset_latency_mean, "%.2f") : "null");
  j += ", \"onset_latency_max_frames\": " + (p.onset_sessions ? std::to_string(p.onset_latency_max) : "null");
  j += ", \"releases\": " + std::to_string(p.releases);
  j += ", \"contact_loss_detected\": " + std::to_string(p.contact_loss_detected);
  j += ", \"contact_loss_latency_frames\": " +
       (p.contact_loss_detected ? Num(p.contact_loss_latency_mean, "%.2f") : "null");
  j += ", \"contact_loss_after_i_zero_max_frames\": " +
       (p.contact_loss_detected ? std::to_string(p.contact_loss_after_i_zero_max) : "null");
  j += ", \"false_deformation_events\": " + std::to_string(p.false_deformation_events);
  j += ", \"early_deformation_events\": " + std::to_string(p.early_deformation_events);
  j += ", \"false_contact_loss_events\": " + std::to_string(p.false_contact_loss_events);
  j += ", \"deformation_events\": " + std::to_string(p.deformation_events);
  j += ", \"deformation_event_latency_sessions\": " + std::to_string(p.deformation_event_latencies.size());
  j += ", \"deformation_event_latency_median_frames\": " + Num(p.deformation_event_latency_median(), "%.1f");
  return j + "}";
}

std::string Signed(bool has, int v) {
  if (!has) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%+d", v);
  return b;
}

}  // namespace

double PooledScore::deformation_event_latency_median() const {
  if (deformation_event_latencies.empty()) return std::nan("");
  std::vector<int> v = deformation_event_latencies;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void PooledScore::Add(const SessionScore& s) {
  ++sessions;
  deformation_events += s.deformation_events;
  if (s.has_deformation_event_latency) deformation_event_latencies.push_back(s.deformation_event_latency_frames);
  confusion.Add(s.confusion);
  if (s.has_onset_latency) {
    onset_latency_mean += (s.onset_latency_frames - onset_latency_mean) / ++onset_sessions;
    onset_latency_max = onset_sessions == 1 ? s.onset_latency_frames : std::max(onset_latency_max, s.onset_latency_frames);
  }
  if (s.release_frame != kNoFrame) ++releases;
  if (s.has_contact_loss_latency) {
    ++contact_loss_detected;
    contact_loss_latency_mean += (s.contact_loss_latency_frames - contact_loss_latency_mean) / contact_loss_detected;
    if (s.has_contact_loss_after_i_zero)
      contact_loss_after_i_zero_max = std::max(contact_loss_after_i_zero_max, s.contact_loss_after_i_zero_frames);
  }
  false_deformation_events += s.false_deformation_events;
  early_deformation_events += s.early_deformation_events;
  false_contact_loss_events += s.false_contact_loss_events;
}

void AddSession(EvaluationReport& report, SessionResult result) {
  report.objects[result.object].Add(result.score);
  report.overall.Add(result.score);
  report.sessions.push_back(std::move(result));
}

std::string FormatTable(const EvaluationReport& r) {
  std::string t;
  char line[320];
  std::snprintf(line, sizeof line, "%-34s %-7s %-10s %6s %6s %6s %6s %6s %7s %7s %5s %5s\n", "session", "object",
                "scenario", "frames", "sens", "spec", "acc", "onset", "latency", "c-loss", "early", "false");
  t += line;
  for (const SessionResult& s : r.sessions) {
    const SessionScore& c = s.score;
    std::string name = s.path;
    if (name.size() > 34) name = "..." + name.substr(name.size() - 31);
    std::snprintf(line, sizeof line, "%-34s %-7s %-10s %6d %6s %6s %6s %6d %7s %7s %5d %5d\n", name.c_str(),
                  s.object.c_str(), s.scenario.c_str(), c.frames, Cell(c.confusion.sensitivity()).c_str(),
                  Cell(c.confusion.specificity()).c_str(), Cell(c.confusion.accuracy()).c_str(), c.reference_onset,
                  Signed(c.has_onset_latency, c.onset_latency_frames).c_str(),
                  c.missed_contact_loss ? "missed" : Signed(c.has_contact_loss_latency, c.contact_loss_latency_frames).c_str(),
                  c.early_deformation_events, c.false_deformation_events + c.false_contact_loss_events);
    t += line;
  }
  t += "\n";
  std::snprintf(line, sizeof line, "%-9s %8s %11s %11s %9s %14s %14s %10s %12s %12s\n", "object", "sessions",
                "sensitivity", "specificity", "accuracy", "onset lat mean", "contact losses", "c-loss lat",
                "after I->0", "early / false");
  t += line;
  auto row = [&](const std::string& name, const PooledScore& p) {
    const std::string losses = std::to_string(p.contact_loss_detected) + "/" + std::to_string(p.releases);
    const std::string alarms = std::to_string(p.early_deformation_events) + " / " +
                               std::to_string(p.false_deformation_events + p.false_contact_loss_events);
    std::snprintf(line, sizeof line, "%-9s %8d %11s %11s %9s %14s %14s %10s %12s %13s\n", name.c_str(), p.sessions,
                  Cell(p.confusion.sensitivity()).c_str(), Cell(p.confusion.specificity()).c_str(),
                  Cell(p.confusion.accuracy()).c_str(), p.onset_sessions ? Num(p.onset_latency_mean, "%+.1f").c_str() : "-",
                  losses.c_str(), p.contact_loss_detected ? Num(p.contact_loss_latency_mean, "%+.1f").c_str() : "-",
                  p.contact_loss_detected ? Signed(true, p.contact_loss_after_i_zero_max).c_str() : "-",
                  alarms.c_str());
    t += line;
  };
  for (const auto& [name, p] : r.objects) row(name, p);
  row("overall", r.overall);
  t += std::string("rule: ") + ScoreRuleName(r.rule) +
       (r.rule == ScoreRule::kPaper ? " (reference: a step at the onset of hand motion, as the paper)"
                                    : " (reference: truth.csv 'deformed')") +
       "; latencies in frames (30 Hz): onset vs the reference's rising edge, c-loss (mean) vs the\n"
       "frame the object left the hand, after I->0 (max) vs the first frame with I = 0; early = deformed\n"
       "events in contact before the reference, false = deformed events before any contact + false contact losses\n";
  return t;
}

std::string FormatJson(const EvaluationReport& r) {
  std::string j = "{\"rule\": " + Quote(ScoreRuleName(r.rule)) + ", \"objects\": {";
  bool first = true;
  for (const auto& [name, p] : r.objects) {
    j += (first ? "" : ", ") + Quote(name) + ": " + PooledJson(p);
    first = false;
  }
  j += "}, \"overall\": " + PooledJson(r.overall) + ", \"sessions\": [";
  first = true;
  for (const SessionResult& s : r.sessions) {
    const SessionScore& c = s.score;
    j += first ? "" : ", ";
    first = false;
    j += "{\"path\": " + Quote(s.path) + ", \"object\": " + Quote(s.object) + ", \"scenario\": " + Quote(s.scenario);
    j += ", \"frames\": " + std::to_string(c.frames) + ", \"scored\": " + std::to_string(c.scored);
    j += ", \"sensitivity\": " + Num(c.confusion.sensitivity()) + ", \"specificity\": " +
         Num(c.confusion.specificity()) + ", \"accuracy\": " + Num(c.confusion.accuracy());
    j += ", \"tp\": " + std::to_string(c.confusion.tp) + ", \"tn\": " + std::to_string(c.confusion.tn) +
         ", \"fp\": " + std::to_string(c.confusion.fp) + ", \"fn\": " + std::to_string(c.confusion.fn);
    j += ", \"reference_onset\": " + (c.reference_onset >= 0 ? std::to_string(c.reference_onset) : "null");
    j += ", \"detected_onset\": " + (c.detected_onset >= 0 ? std::to_string(c.detected_onset) : "null");
    j += ", \"onset_latency_frames\": " + (c.has_onset_latency ? std::to_string(c.onset_latency_frames) : "null");
    j += ", \"release_frame\": " + (c.release_frame >= 0 ? std::to_string(c.release_frame) : "null");
    j += ", \"contact_lost_frame\": " + (c.contact_lost_frame >= 0 ? std::to_string(c.contact_lost_frame) : "null");
    j += ", \"contact_loss_latency_frames\": " +
         (c.has_contact_loss_latency ? std::to_string(c.contact_loss_latency_frames) : "null");
    j += ", \"contact_loss_after_i_zero_frames\": " +
         (c.has_contact_loss_after_i_zero ? std::to_string(c.contact_loss_after_i_zero_frames) : "null");
    j += ", \"first_contact_frame\": " + (c.first_contact_frame >= 0 ? std::to_string(c.first_contact_frame) : "null");
    j += ", \"false_deformation_events\": " + std::to_string(c.false_deformation_events);
    j += ", \"early_deformation_events\": " + std::to_string(c.early_deformation_events);
    j += ", \"false_contact_loss_events\": " + std::to_string(c.false_contact_loss_events);
    j += ", \"deformation_events\": " + std::to_string(c.deformation_events);
    j += ", \"truth_deformed_frame\": " +
         (c.truth_deformed_frame >= 0 ? std::to_string(c.truth_deformed_frame) : "null");
    j += ", \"first_deformation_event_frame\": " +
         (c.first_deformation_event_frame >= 0 ? std::to_string(c.first_deformation_event_frame) : "null");
    j += ", \"deformation_event_latency_frames\": " +
         (c.has_deformation_event_latency ? std::to_string(c.deformation_event_latency_frames) : "null");
    j += ", \"missed_contact_loss\": " + std::string(c.missed_contact_loss ? "true" : "false");
    j += ", \"pipeline_ms_mean\": " + Num(s.mean_ms, "%.3f") + "}";
  }
  return j + "]}\n";
}

}  // namespace gw::host
