#pragma once
// Comparing two images the way idiff does (thresholds, percentages, exit
// codes), plus a noise-aware test for Monte Carlo renders. Compare() only
// computes; formatting the report is the caller's business (smear diff, the
// regression suite).
//
// Threshold semantics (idiff's): an error is |ref - test|, or with
// `relative` |ref - test| / ((|ref| + |test|) / 2) (0 when both are 0). A pixel
// "fails" when any compared channel's error exceeds `fail`; the result is FAIL
// when more than fail_percent % of the pixels fail, or any error exceeds
// `hard_fail`; WARN likewise with warn / warn_percent. Per-channel counts are
// the same rule applied to that channel alone. Mean, RMS and PSNR are always of
// the absolute error over every finite compared value; PSNR = 20 log10(1 / RMS),
// i.e. a peak of 1 as idiff. Any NaN or Inf in TEST fails; NaN/Inf in REF is
// counted and left out of the statistics.
//
// Variance channels (the convention the renderer writes): for a colour channel
// C (e.g. "R", "diffuse.G") the channel "C.variance" holds the variance OF THE
// PIXEL MEAN, i.e. sample variance / spp, in the same units squared. An
// optional integer header attribute "spp" gives the samples per pixel.
// Variance channels are never compared as channels unless named explicitly.
//
// Noise-aware mode (Mitsuba 3's render-test Z-test, extended): for every
// compared channel C that REF has "C.variance" for, each pixel gets
//   z = (test - ref) / sqrt(var_ref + var_test)
// where var_test is TEST's own "C.variance" when TEST has it, else
// var_ref * spp_ref / spp_test when both files carry "spp", else var_ref (the
// same sample count assumed). The two-sided p-value is erfc(|z| / sqrt 2).
// Per-pixel tests catch local errors; a biased image whose bias is far below
// the per-pixel noise passes them all, so for each channel we also test the
// mean difference over the image, z = sum(test - ref) / sqrt(sum(var)), which
// is sqrt(N) times more sensitive. All N per-pixel tests and the per-channel
// mean tests form one family: FAIL when the smallest p-value is below the
// Šidák level 1 - (1 - alpha)^(1 / tests). Pixels are assumed independent (box
// reconstruction filter); a wide filter correlates neighbours and makes the
// mean test too strict.
// Storage precision: kZeroVarianceAbsTolerance + kZeroVarianceRelTolerance *
// |ref| is added to every pixel's standard deviation in quadrature, so a
// constant value (e.g. background) must agree to within a few tolerances,
// and a value whose samples all agreed in REF but not quite all in TEST is
// weighed against the precision rather than failed outright. Values whose
// measured variance is below the tolerance squared do not enter the mean
// tests (they would only measure rounding).
// Channels without a REF variance channel: by default they are left out in
// noise-aware mode (a render's A, Z, N, albedo... are noisy too but carry no
// variance, so a threshold would fail them) and listed in
// CompareResult::no_variance_channels; channels named in `channels` are
// always compared, those without variance by the thresholds above.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace smear::image {

// Ordered so that the worse of two results is the larger; values are exit codes.
enum class Status { Pass = 0, Warn = 1, Fail = 2, Mismatch = 3, FileError = 4 };

int ExitCode(Status status);
Status Worse(Status a, Status b);
const char* StatusName(Status status);  // "pass", "warn", "fail", "mismatch", "file_error"

struct Thresholds {
    double fail = 1e-6;
    double fail_percent = 0.0;
    double hard_fail = std::numeric_limits<double>::infinity();
    double warn = 1e-6;
    double warn_percent = 0.0;
    bool relative = false;
};

enum class NoiseMode { Auto, On, Off };

// Storage tolerance where the variance is zero: float32 round-off is far
// below it, and it is twice half-float's relative rounding step (2^-11), so a
// test written as half still matches a float reference.
inline constexpr double kZeroVarianceAbsTolerance = 1e-6;
inline constexpr double kZeroVarianceRelTolerance = 1e-3;

struct CompareOptions {
    Thresholds thresholds;
    // Channels to compare; empty means every channel both images have
    // (except variance channels).
    std::vector<std::string> channels;
    NoiseMode noise = NoiseMode::Auto;
    double alpha = 0.01;
    bool compute_ssim = true;
};

struct PixelLocation {
    int x = -1;  // -1: nowhere (no such value)
    int y = -1;
    std::string channel;
};

struct ErrorStats {
    std::int64_t values = 0;  // finite compared values
    double mean_error = 0.0;
    double rms_error = 0.0;
    double psnr = std::numeric_limits<double>::infinity();
    double max_error = 0.0;  // absolute
    PixelLocation max_at;
    double ref_at_max = 0.0;
    double test_at_max = 0.0;
    double max_relative_error = 0.0;
    PixelLocation max_relative_at;
    // Per channel: values over the threshold; overall: pixels (idiff counts pixels).
    std::int64_t warn_count = 0;
    std::int64_t fail_count = 0;
    double warn_percent = 0.0;
    double fail_percent = 0.0;
    std::int64_t test_nan = 0;
    std::int64_t test_inf = 0;
    std::int64_t ref_nan = 0;
    std::int64_t ref_inf = 0;
    PixelLocation first_test_nonfinite;
    std::optional<double> ssim;  // absent for images smaller than the SSIM window
};

struct ChannelStats {
    std::string name;
    ErrorStats stats;
    bool noise_tested = false;  // gated by the Z-test rather than thresholds
    // Mean-difference test (noise-tested channels only).
    double mean_z = 0.0;
    double mean_p = 1.0;
};

struct NoiseTestResult {
    bool performed = false;
    std::string variance_source;  // "ref+test", "ref*spp", "ref (equal spp assumed)"
    std::int64_t pixel_tests = 0;
    std::int64_t mean_tests = 0;
    double alpha = 0.01;
    double sidak_level = 0.0;  // p-values below this fail
    double min_p = 1.0;
    double z_at_min = 0.0;
    PixelLocation min_p_at;        // x = y = -1 when the minimum is a mean test
    std::int64_t significant = 0;  // tests with p below sidak_level
    std::int64_t zero_variance_values = 0;
    std::int64_t zero_variance_failures = 0;
    bool passed = true;
};

struct CompareResult {
    Status status = Status::Pass;
    // Why the status is what it is, one sentence each (empty for a plain pass).
    std::vector<std::string> reasons;
    std::string part_name;
    int part_index = 0;
    int width = 0;
    int height = 0;
    std::vector<ChannelStats> channels;
    ErrorStats overall;
    NoiseTestResult noise;
    // Channels one image has and the other lacks, not compared.
    std::vector<std::string> ref_only_channels;
    std::vector<std::string> test_only_channels;
    // Shared channels skipped in noise-aware mode for lack of a variance channel.
    std::vector<std::string> no_variance_channels;
};

// Which channels of ref and test are compared, resolved from the options.
struct ChannelPairs {
    std::vector<std::string> names;
    std::vector<int> ref_index;
    std::vector<int> test_index;
    std::vector<std::string> ref_only;
    std::vector<std::string> test_only;
    std::string error;  // non-empty: a requested channel is missing, or none in common
};

bool IsVarianceChannel(const std::string& name);
ChannelPairs SelectChannels(const Image& ref, const Image& test,
                            const std::vector<std::string>& requested);

CompareResult Compare(const Image& ref, const Image& test, const CompareOptions& options);

// Per-file comparison: parts are matched by name, else by index.
struct FileCompareResult {
    Status status = Status::Pass;
    std::vector<std::string> reasons;
    std::vector<CompareResult> parts;
    std::vector<std::string> ref_only_parts;  // "name" or "#index", not compared
    std::vector<std::string> test_only_parts;
};

// Index pairs (ref part, test part) to compare.
std::vector<std::pair<int, int>> MatchParts(const std::vector<Image>& ref,
                                            const std::vector<Image>& test);
FileCompareResult CompareFiles(const std::vector<Image>& ref, const std::vector<Image>& test,
                               const CompareOptions& options);

// |ref - test| per compared channel (channel names as compared), same size;
// NaN where either value is NaN.
Image AbsoluteDifference(const Image& ref, const Image& test, const ChannelPairs& pairs);

// Per pixel, the largest error (absolute, or relative when asked) over the
// compared channels; NaN when any compared value of TEST or REF is not finite.
std::vector<float> PerPixelMaxError(const Image& ref, const Image& test, const ChannelPairs& pairs,
                                    bool relative);

}  // namespace smear::image
