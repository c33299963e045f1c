// How far the kiosk's frame strays from the ray-traced truth (issue 7): CIEDE2000 per pixel, summarised on the
// metal (p > 0.5) and on the lacquer separately, and drawn as a heat map beside the two pictures.
//
// Only the inside of the pieces counts: pixels whose centre and whose eight neighbours' centres all hit a piece.
// On the silhouette the kiosk's one sample per pixel and the tracer's supersampled edge must differ, and that
// difference is aliasing, not the approximation being measured.
#pragma once

#include <string>
#include <vector>

#include "core/image/image.h"

namespace urushi::cli {

inline constexpr double kNoticeableDeltaE = 5.0;  // the threshold: two colours read as different

struct DeltaEStats {
  long pixels = 0;
  double mean = 0, p99 = 0, max = 0;
  double share_over = 0;  // of the pixels with ΔE > kNoticeableDeltaE
};

struct FidelityReport {
  DeltaEStats all, metal, lacquer;
  std::vector<float> delta_e;  // per pixel, top-down; -1 outside the pieces' insides
};

// `surface` is MakieTracer::surface_at_pixel_centres: r = p, a = 1 on a piece.
FidelityReport measure_fidelity(const ImageRgba8& kiosk, const ImageRgba8& traced, const ImageRgbaF& surface);

// ΔE as colour: dark blue below 1 (not noticeable), through cyan and green to yellow at 5 and red at 10, white
// from 20; grey outside the measured pixels.
ImageRgba8 delta_e_heat_map(const FidelityReport& report, int width, int height);

// The kiosk frame, the traced frame and the heat map side by side with their titles, a colour bar and the
// numbers.
ImageRgba8 fidelity_picture(const ImageRgba8& kiosk, const ImageRgba8& traced, const FidelityReport& report,
                            const std::string& traced_title);

// One line: "metal ΔE mean 1.23 p99 4.56 >5 0.7% (n 1234) | lacquer … | all …".
std::string summary_line(const FidelityReport& report);

}  // namespace urushi::cli
