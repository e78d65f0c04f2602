#include "markerboard/apriltag_detector.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

#include <algorithm>
#include <new>

namespace gw::board {

namespace {

apriltag_family_t* CreateFamily(calib::TagFamily f) {
  switch (f) {
    case calib::TagFamily::kTag36h11: return tag36h11_create();
    case calib::TagFamily::kTagStandard41h12: return tagStandard41h12_create();
  }
  return nullptr;
}

void DestroyFamily(calib::TagFamily f, apriltag_family_t* fam) {
  if (!fam) return;
  switch (f) {
    case calib::TagFamily::kTag36h11: tag36h11_destroy(fam); break;
    case calib::TagFamily::kTagStandard41h12: tagStandard41h12_destroy(fam); break;
  }
}

// AprilTag samples pixel i at i + 0.5 (apriltag.c value_for_pixel: floor(px - 0.5)), so its
// corner coordinates are ours + 0.5.
constexpr double kAprilTagPixelOffset = 0.5;

}  // namespace

Result<std::unique_ptr<AprilTagDetector>> AprilTagDetector::Create(calib::TagFamily family,
                                                                   const AprilTagOptions& o) {
  if (o.max_hamming < 0 || o.max_hamming > 3) return InvalidArgument("apriltag: max_hamming %d outside 0..3", o.max_hamming);
  if (!(o.quad_decimate >= 1.0f && o.quad_decimate <= 4.0f)) {
    return InvalidArgument("apriltag: quad_decimate %g outside 1..4", static_cast<double>(o.quad_decimate));
  }
  if (o.threads < 1 || o.threads > 8) return InvalidArgument("apriltag: threads %d outside 1..8", o.threads);
  std::unique_ptr<AprilTagDetector> d(new (std::nothrow) AprilTagDetector());
  if (!d) return ResourceExhausted("apriltag: out of memory");
  d->family_kind_ = family;
  d->options_ = o;
  d->family_ = CreateFamily(family);
  d->td_ = apriltag_detector_create();
  if (!d->family_ || !d->td_) return ResourceExhausted("apriltag: cannot create the detector");
  apriltag_detector_add_family_bits(d->td_, d->family_, o.max_hamming);
  d->td_->quad_decimate = o.quad_decimate;
  d->td_->quad_sigma = 0.0f;
  d->td_->nthreads = o.threads;
  d->td_->refine_edges = 1;
  d->td_->decode_sharpening = 0.25;
  return d;
}

AprilTagDetector::~AprilTagDetector() {
  if (td_) apriltag_detector_destroy(td_);
  DestroyFamily(family_kind_, family_);
}

Status AprilTagDetector::Detect(std::span<const std::uint8_t> grey, int width, int height,
                                std::vector<calib::TagDetection>& out) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192 ||
      grey.size() != static_cast<std::size_t>(width) * height) {
    return InvalidArgument("apriltag: image of %zu bytes is not %d x %d", grey.size(), width, height);
  }
  // A copy: with quad_sigma != 0 or decimation the library may write to its input.
  std::vector<std::uint8_t> buf(grey.begin(), grey.end());
  image_u8_t im{width, height, width, buf.data()};
  zarray_t* found = apriltag_detector_detect(td_, &im);
  if (!found) return ResourceExhausted("apriltag: detection failed (out of memory)");
  std::vector<std::pair<float, calib::TagDetection>> kept;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    if (det->hamming > options_.max_hamming || det->decision_margin < options_.min_decision_margin) continue;
    calib::TagDetection t;
    t.id = det->id;
    for (int c = 0; c < 4; ++c) {
      t.corners[static_cast<std::size_t>(c)] = {det->p[c][0] - kAprilTagPixelOffset, det->p[c][1] - kAprilTagPixelOffset};
    }
    const auto same = std::find_if(kept.begin(), kept.end(), [&](const auto& k) { return k.second.id == t.id; });
    if (same == kept.end()) {
      kept.emplace_back(det->decision_margin, t);
    } else if (det->decision_margin > same->first) {
      *same = {det->decision_margin, t};
    }
  }
  apriltag_detections_destroy(found);
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.second.id < b.second.id; });
  for (const auto& k : kept) out.push_back(k.second);
  return Status::Ok();
}

Status AprilTagDetector::DetectRgb(std::span<const std::uint8_t> rgb, int width, int height,
                                   std::vector<calib::TagDetection>& out) {
  if (width < 1 || height < 1 || rgb.size() != 3 * static_cast<std::size_t>(width) * height) {
    return InvalidArgument("apriltag: RGB image of %zu bytes is not %d x %d x 3", rgb.size(), width, height);
  }
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    grey[i] = static_cast<std::uint8_t>((rgb[3 * i] + rgb[3 * i + 1] + rgb[3 * i + 2] + 1) / 3);
  }
  return Detect(grey, width, height, out);
}

Result<calib::TagPattern> AprilTagPattern(calib::TagFamily family, int id) {
  apriltag_family_t* f = CreateFamily(family);
  if (!f) return ResourceExhausted("apriltag: cannot create the family");
  if (id < 0 || static_cast<std::uint32_t>(id) >= f->ncodes || f->total_width > calib::TagPattern::kMaxWidth) {
    const unsigned n = f->ncodes;
    DestroyFamily(family, f);
    return InvalidArgument("apriltag: id %d outside %s's 0..%u", id, calib::TagFamilyName(family), n - 1);
  }
  calib::TagPattern p;
  p.id = id;
  p.width_at_border = f->width_at_border;
  p.total_width = f->total_width;
  p.min_coord = (f->width_at_border - f->total_width) / 2;
  // Rings: the border ring (cells 0 and width_at_border - 1) black and the ring outside it
  // white (reversed_border: the other way round); every other cell is a data bit below.
  const int w = f->width_at_border;
  for (int y = p.min_coord; y < p.min_coord + p.total_width; ++y) {
    for (int x = p.min_coord; x < p.min_coord + p.total_width; ++x) {
      const int ring = std::min(std::min(x, y), std::min(w - 1 - x, w - 1 - y));  // 0 = border, -1 = outside
      const bool border_black = !f->reversed_border;
      const bool white = ring == 0 ? !border_black : (ring < 0 ? border_black : false);
      p.white[static_cast<std::size_t>((y - p.min_coord) * p.total_width + (x - p.min_coord))] = white ? 1 : 0;
    }
  }
  // Data bits, most significant first (apriltag.c quad_decode shifts rcode left per bit).
  const std::uint64_t code = f->codes[id];
  for (std::uint32_t i = 0; i < f->nbits; ++i) {
    const int x = static_cast<int>(f->bit_x[i]), y = static_cast<int>(f->bit_y[i]);
    const bool bit = ((code >> (f->nbits - 1 - i)) & 1u) != 0;
    p.white[static_cast<std::size_t>((y - p.min_coord) * p.total_width + (x - p.min_coord))] = bit ? 1 : 0;
  }
  DestroyFamily(family, f);
  return p;
}

}  // namespace gw::board
