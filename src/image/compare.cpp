#include "image/compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <span>

#include "image/ssim.h"

namespace smear::image {

int ExitCode(Status status) {
    return static_cast<int>(status);
}

Status Worse(Status a, Status b) {
    return static_cast<int>(a) >= static_cast<int>(b) ? a : b;
}

const char* StatusName(Status status) {
    switch (status) {
        case Status::Pass:
            return "pass";
        case Status::Warn:
            return "warn";
        case Status::Fail:
            return "fail";
        case Status::Mismatch:
            return "mismatch";
        case Status::FileError:
            return "file_error";
    }
    return "file_error";
}

namespace {

constexpr const char* kVarianceSuffix = ".variance";

std::string Where(const PixelLocation& at) {
    return fmt::format("({}, {}) channel {}", at.x, at.y, at.channel);
}

std::optional<long long> ParseSpp(const Image& image) {
    const auto it = image.attributes.find("spp");
    if (it == image.attributes.end()) return std::nullopt;
    long long value = 0;
    const char* begin = it->second.data();
    const char* end = begin + it->second.size();
    const auto [ptr, err] = std::from_chars(begin, end, value);
    if (err != std::errc() || ptr != end || value <= 0) return std::nullopt;
    return value;
}

struct Accumulator {
    double sum_abs = 0.0;
    double sum_sq = 0.0;

    void Finish(ErrorStats& s) const {
        if (s.values == 0) return;
        s.mean_error = sum_abs / static_cast<double>(s.values);
        s.rms_error = std::sqrt(sum_sq / static_cast<double>(s.values));
        s.psnr = s.rms_error > 0.0 ? 20.0 * std::log10(1.0 / s.rms_error)
                                   : std::numeric_limits<double>::infinity();
    }
};

void AddValue(ErrorStats& s, Accumulator& acc, double a, double b, double d, double rel, int x,
              int y, const std::string& channel) {
    ++s.values;
    acc.sum_abs += d;
    acc.sum_sq += d * d;
    if (d > s.max_error || s.max_at.x < 0) {
        s.max_error = d;
        s.max_at = {x, y, channel};
        s.ref_at_max = a;
        s.test_at_max = b;
    }
    if (rel > s.max_relative_error || s.max_relative_at.x < 0) {
        s.max_relative_error = rel;
        s.max_relative_at = {x, y, channel};
    }
}

void CountNonFinite(ErrorStats& s, float a, float b, int x, int y, const std::string& channel) {
    if (std::isnan(b)) ++s.test_nan;
    if (std::isinf(b)) ++s.test_inf;
    if (std::isnan(a)) ++s.ref_nan;
    if (std::isinf(a)) ++s.ref_inf;
    if (!std::isfinite(b) && s.first_test_nonfinite.x < 0) s.first_test_nonfinite = {x, y, channel};
}

double RelativeError(double a, double b) {
    const double d = std::fabs(a - b);
    if (d == 0.0) return 0.0;
    return d / ((std::fabs(a) + std::fabs(b)) / 2.0);
}

// 1 - (1 - alpha)^(1/n) without cancellation for large n.
double SidakLevel(double alpha, std::int64_t n) {
    if (n <= 0) return alpha;
    return -std::expm1(std::log1p(-alpha) / static_cast<double>(n));
}

double TwoSidedP(double z) {
    return std::erfc(std::fabs(z) / std::sqrt(2.0));
}

}  // namespace

bool IsVarianceChannel(const std::string& name) {
    const std::string_view suffix(kVarianceSuffix);
    return name.size() > suffix.size() &&
           std::string_view(name).substr(name.size() - suffix.size()) == suffix;
}

ChannelPairs SelectChannels(const Image& ref, const Image& test,
                            const std::vector<std::string>& requested) {
    ChannelPairs pairs;
    auto add = [&](const std::string& name) {
        pairs.names.push_back(name);
        pairs.ref_index.push_back(ref.ChannelIndex(name));
        pairs.test_index.push_back(test.ChannelIndex(name));
    };
    if (!requested.empty()) {
        std::vector<std::string> missing;
        for (const std::string& name : requested) {
            const bool in_ref = ref.ChannelIndex(name) >= 0;
            const bool in_test = test.ChannelIndex(name) >= 0;
            if (in_ref && in_test)
                add(name);
            else
                missing.push_back(fmt::format("\"{}\" (missing from {})", name,
                                              !in_ref && !in_test ? "REF and TEST"
                                              : !in_ref           ? "REF"
                                                                  : "TEST"));
        }
        if (!missing.empty())
            pairs.error = fmt::format("requested channel{} {}; REF has {}, TEST has {}",
                                      missing.size() > 1 ? "s" : "", fmt::join(missing, ", "),
                                      fmt::join(ref.channels, ","), fmt::join(test.channels, ","));
        return pairs;
    }
    for (const std::string& name : ref.channels) {
        if (IsVarianceChannel(name)) continue;
        if (test.ChannelIndex(name) >= 0)
            add(name);
        else
            pairs.ref_only.push_back(name);
    }
    for (const std::string& name : test.channels)
        if (!IsVarianceChannel(name) && ref.ChannelIndex(name) < 0) pairs.test_only.push_back(name);
    if (pairs.names.empty())
        pairs.error = fmt::format("no channels in common: REF has {}, TEST has {}",
                                  fmt::join(ref.channels, ","), fmt::join(test.channels, ","));
    return pairs;
}

CompareResult Compare(const Image& ref, const Image& test, const CompareOptions& options) {
    CompareResult result;
    result.part_name = ref.part_name;
    result.width = ref.width;
    result.height = ref.height;
    auto mismatch = [&](std::string reason) {
        result.status = Status::Mismatch;
        result.reasons.push_back(std::move(reason));
        return result;
    };
    if (ref.width != test.width || ref.height != test.height)
        return mismatch(fmt::format("size differs: REF is {}x{}, TEST is {}x{}", ref.width,
                                    ref.height, test.width, test.height));
    if (ref.x_origin != test.x_origin || ref.y_origin != test.y_origin)
        return mismatch(fmt::format("data window origin differs: REF at ({}, {}), TEST at ({}, {})",
                                    ref.x_origin, ref.y_origin, test.x_origin, test.y_origin));
    ChannelPairs pairs = SelectChannels(ref, test, options.channels);
    result.ref_only_channels = pairs.ref_only;
    result.test_only_channels = pairs.test_only;
    if (!pairs.error.empty()) return mismatch(pairs.error);

    bool any_variance = false;
    for (const std::string& name : pairs.names)
        any_variance = any_variance || ref.ChannelIndex(name + kVarianceSuffix) >= 0;
    if (options.noise == NoiseMode::On && !any_variance)
        return mismatch(fmt::format(
            "noise-aware mode needs variance channels in REF (e.g. \"{}{}\"), REF has {}",
            pairs.names[0], kVarianceSuffix, fmt::join(ref.channels, ",")));
    const bool noise = options.noise != NoiseMode::Off && any_variance;
    if (noise && options.channels.empty()) {
        ChannelPairs kept;
        for (std::size_t j = 0; j < pairs.names.size(); ++j) {
            if (ref.ChannelIndex(pairs.names[j] + kVarianceSuffix) < 0) {
                result.no_variance_channels.push_back(pairs.names[j]);
                continue;
            }
            kept.names.push_back(pairs.names[j]);
            kept.ref_index.push_back(pairs.ref_index[j]);
            kept.test_index.push_back(pairs.test_index[j]);
        }
        pairs = std::move(kept);
    }

    const std::size_t nc = pairs.names.size();
    std::vector<int> ref_var(nc, -1), test_var(nc, -1);
    for (std::size_t j = 0; j < nc; ++j) {
        ref_var[j] = ref.ChannelIndex(pairs.names[j] + kVarianceSuffix);
        test_var[j] = test.ChannelIndex(pairs.names[j] + kVarianceSuffix);
    }
    std::vector<bool> noise_tested(nc, false);
    std::int64_t noise_channels = 0;
    for (std::size_t j = 0; j < nc; ++j) {
        noise_tested[j] = noise && ref_var[j] >= 0;
        noise_channels += noise_tested[j] ? 1 : 0;
    }

    // Scale applied to REF's variance to estimate TEST's when TEST has none.
    const auto ref_spp = ParseSpp(ref), test_spp = ParseSpp(test);
    const double spp_scale =
        ref_spp && test_spp ? static_cast<double>(*ref_spp) / static_cast<double>(*test_spp) : 1.0;
    NoiseTestResult& nt = result.noise;
    nt.performed = noise;
    nt.alpha = options.alpha;
    if (noise) {
        bool all_test_var = true;
        for (std::size_t j = 0; j < nc; ++j)
            if (noise_tested[j] && test_var[j] < 0) all_test_var = false;
        nt.variance_source = all_test_var          ? "ref+test"
                             : ref_spp && test_spp ? "ref*spp"
                                                   : "ref (equal spp assumed)";
        nt.pixel_tests = static_cast<std::int64_t>(ref.width) * ref.height * noise_channels;
        nt.mean_tests = noise_channels;
        nt.sidak_level = SidakLevel(options.alpha, nt.pixel_tests + nt.mean_tests);
    }

    const Thresholds& th = options.thresholds;
    result.channels.resize(nc);
    std::vector<Accumulator> acc(nc);
    Accumulator overall_acc;
    std::vector<double> mean_sum_d(nc, 0.0), mean_sum_v(nc, 0.0);
    std::string bad_variance;
    double max_metric = 0.0;
    for (std::size_t j = 0; j < nc; ++j) {
        result.channels[j].name = pairs.names[j];
        result.channels[j].noise_tested = noise_tested[j];
    }
    auto note_p = [&](double p, double z, int x, int y, const std::string& channel) {
        if (p < nt.sidak_level) ++nt.significant;
        if (p < nt.min_p || (nt.min_p_at.x < 0 && nt.min_p_at.channel.empty())) {
            nt.min_p = p;
            nt.z_at_min = z;
            nt.min_p_at = {x, y, channel};
        }
    };

    for (int y = 0; y < ref.height; ++y) {
        for (int x = 0; x < ref.width; ++x) {
            bool pixel_warn = false, pixel_fail = false;
            for (std::size_t j = 0; j < nc; ++j) {
                ChannelStats& ch = result.channels[j];
                const float fa = ref.At(x, y, pairs.ref_index[j]);
                const float fb = test.At(x, y, pairs.test_index[j]);
                if (!std::isfinite(fa) || !std::isfinite(fb)) {
                    CountNonFinite(ch.stats, fa, fb, x, y, ch.name);
                    CountNonFinite(result.overall, fa, fb, x, y, ch.name);
                    continue;
                }
                const double a = fa, b = fb;
                const double d = std::fabs(a - b);
                const double rel = RelativeError(a, b);
                AddValue(ch.stats, acc[j], a, b, d, rel, x, y, ch.name);
                AddValue(result.overall, overall_acc, a, b, d, rel, x, y, ch.name);
                const double metric = th.relative ? rel : d;
                max_metric = std::max(max_metric, metric);
                if (metric > th.warn) {
                    ++ch.stats.warn_count;
                    pixel_warn = pixel_warn || !noise_tested[j];
                }
                if (metric > th.fail) {
                    ++ch.stats.fail_count;
                    pixel_fail = pixel_fail || !noise_tested[j];
                }
                if (!noise_tested[j]) continue;

                const double var_ref = ref.At(x, y, ref_var[j]);
                const double var_test =
                    test_var[j] >= 0 ? test.At(x, y, test_var[j]) : var_ref * spp_scale;
                if (!(var_ref >= 0.0) || !std::isfinite(var_ref) || !(var_test >= 0.0) ||
                    !std::isfinite(var_test)) {
                    if (bad_variance.empty())
                        bad_variance = fmt::format(
                            "invalid variance at ({}, {}) channel {}{}: REF {}, TEST {} (must "
                            "be finite and >= 0)",
                            x, y, ch.name, kVarianceSuffix, var_ref, var_test);
                    continue;
                }
                const double tolerance =
                    kZeroVarianceAbsTolerance + kZeroVarianceRelTolerance * std::fabs(a);
                // The storage precision is one more source of spread: adding
                // it as variance lets a value whose samples all agreed in REF
                // (variance 0) and nearly all in TEST (a tiny variance) be
                // weighed against that precision instead of failing outright,
                // while a noiseless value that moves by several tolerances
                // still fails.
                const double var_measured = var_ref + var_test;
                const double z = (b - a) / std::sqrt(var_measured + tolerance * tolerance);
                note_p(TwoSidedP(z), z, x, y, ch.name);
                if (var_measured <= tolerance * tolerance) {
                    // Too little noise for the mean test, which would only
                    // measure rounding.
                    ++nt.zero_variance_values;
                    if (d > tolerance) ++nt.zero_variance_failures;
                    continue;
                }
                mean_sum_d[j] += b - a;
                mean_sum_v[j] += var_measured;
            }
            if (pixel_warn) ++result.overall.warn_count;
            if (pixel_fail) ++result.overall.fail_count;
        }
    }

    const double npels = static_cast<double>(ref.width) * static_cast<double>(ref.height);
    for (std::size_t j = 0; j < nc; ++j) {
        ErrorStats& s = result.channels[j].stats;
        acc[j].Finish(s);
        s.warn_percent = 100.0 * static_cast<double>(s.warn_count) / npels;
        s.fail_percent = 100.0 * static_cast<double>(s.fail_count) / npels;
        if (noise_tested[j] && mean_sum_v[j] > 0.0) {
            ChannelStats& ch = result.channels[j];
            ch.mean_z = mean_sum_d[j] / std::sqrt(mean_sum_v[j]);
            ch.mean_p = TwoSidedP(ch.mean_z);
            note_p(ch.mean_p, ch.mean_z, -1, -1, ch.name);
        }
    }
    overall_acc.Finish(result.overall);
    result.overall.warn_percent = 100.0 * static_cast<double>(result.overall.warn_count) / npels;
    result.overall.fail_percent = 100.0 * static_cast<double>(result.overall.fail_count) / npels;

    if (options.compute_ssim) {
        double sum = 0.0;
        bool all = true;
        for (std::size_t j = 0; j < nc; ++j) {
            result.channels[j].stats.ssim =
                Ssim(std::span(ref.pixels).subspan(static_cast<std::size_t>(pairs.ref_index[j])),
                     ref.num_channels(),
                     std::span(test.pixels).subspan(static_cast<std::size_t>(pairs.test_index[j])),
                     test.num_channels(), ref.width, ref.height);
            if (result.channels[j].stats.ssim)
                sum += *result.channels[j].stats.ssim;
            else
                all = false;
        }
        if (all) result.overall.ssim = sum / static_cast<double>(nc);
    }

    // Gating, worst first in `reasons`.
    auto raise = [&](Status s, std::string reason) {
        result.status = Worse(result.status, s);
        result.reasons.push_back(std::move(reason));
    };
    const ErrorStats& o = result.overall;
    if (!bad_variance.empty()) raise(Status::FileError, bad_variance);
    if (o.test_nan + o.test_inf > 0)
        raise(Status::Fail, fmt::format("TEST has {} NaN and {} Inf values (first at {})",
                                        o.test_nan, o.test_inf, Where(o.first_test_nonfinite)));
    if (max_metric > th.hard_fail)
        raise(Status::Fail,
              fmt::format("{} error {:.6g} at {} exceeds the hard-fail threshold {:g}",
                          th.relative ? "relative" : "absolute",
                          th.relative ? o.max_relative_error : o.max_error,
                          Where(th.relative ? o.max_relative_at : o.max_at), th.hard_fail));
    const bool any_threshold_channel = noise_channels < static_cast<std::int64_t>(nc);
    if (any_threshold_channel) {
        if (static_cast<double>(o.fail_count) > th.fail_percent / 100.0 * npels)
            raise(Status::Fail,
                  fmt::format("{} pixels ({:.4g}%) exceed the fail threshold {:g} (allowed {:g}%)",
                              o.fail_count, o.fail_percent, th.fail, th.fail_percent));
        else if (static_cast<double>(o.warn_count) > th.warn_percent / 100.0 * npels)
            raise(Status::Warn,
                  fmt::format("{} pixels ({:.4g}%) exceed the warn threshold {:g} (allowed {:g}%)",
                              o.warn_count, o.warn_percent, th.warn, th.warn_percent));
    }
    if (noise && nt.min_p < nt.sidak_level) {
        nt.passed = false;
        const std::string where = nt.min_p_at.x < 0
                                      ? fmt::format("the mean of channel {}", nt.min_p_at.channel)
                                      : Where(nt.min_p_at);
        raise(
            Status::Fail,
            fmt::format("noise-aware test: smallest p-value {:.3g} (z = {:.3g}) at {} is below "
                        "the Sidak level {:.3g} (alpha {:g} over {} tests); {} significant, {} "
                        "zero-variance values differ by more than the storage precision",
                        nt.min_p, nt.z_at_min, where, nt.sidak_level, nt.alpha,
                        nt.pixel_tests + nt.mean_tests, nt.significant, nt.zero_variance_failures));
    }
    return result;
}

std::vector<std::pair<int, int>> MatchParts(const std::vector<Image>& ref,
                                            const std::vector<Image>& test) {
    std::vector<std::pair<int, int>> matches;
    if (ref.size() == 1 && test.size() == 1) return {{0, 0}};
    std::vector<bool> ref_done(ref.size(), false), test_done(test.size(), false);
    for (std::size_t i = 0; i < ref.size(); ++i) {
        if (ref[i].part_name.empty()) continue;
        for (std::size_t j = 0; j < test.size(); ++j) {
            if (!test_done[j] && test[j].part_name == ref[i].part_name) {
                matches.emplace_back(static_cast<int>(i), static_cast<int>(j));
                ref_done[i] = test_done[j] = true;
                break;
            }
        }
    }
    // Unnamed parts fall back to their index.
    for (std::size_t i = 0; i < ref.size() && i < test.size(); ++i) {
        if (ref_done[i] || test_done[i]) continue;
        if (ref[i].part_name.empty() || test[i].part_name.empty()) {
            matches.emplace_back(static_cast<int>(i), static_cast<int>(i));
            ref_done[i] = test_done[i] = true;
        }
    }
    std::sort(matches.begin(), matches.end());
    return matches;
}

FileCompareResult CompareFiles(const std::vector<Image>& ref, const std::vector<Image>& test,
                               const CompareOptions& options) {
    FileCompareResult result;
    const auto matches = MatchParts(ref, test);
    auto label = [](const std::vector<Image>& parts, std::size_t i) {
        return parts[i].part_name.empty() ? fmt::format("#{}", i)
                                          : fmt::format("\"{}\"", parts[i].part_name);
    };
    std::vector<bool> ref_used(ref.size(), false), test_used(test.size(), false);
    for (const auto& [ri, ti] : matches) {
        ref_used[static_cast<std::size_t>(ri)] = test_used[static_cast<std::size_t>(ti)] = true;
        CompareResult part =
            Compare(ref[static_cast<std::size_t>(ri)], test[static_cast<std::size_t>(ti)], options);
        part.part_index = ri;
        result.status = Worse(result.status, part.status);
        result.parts.push_back(std::move(part));
    }
    for (std::size_t i = 0; i < ref.size(); ++i)
        if (!ref_used[i]) result.ref_only_parts.push_back(label(ref, i));
    for (std::size_t i = 0; i < test.size(); ++i)
        if (!test_used[i]) result.test_only_parts.push_back(label(test, i));
    if (matches.empty()) {
        result.status = Status::Mismatch;
        result.reasons.push_back(fmt::format("no parts in common: REF has {}, TEST has {}",
                                             fmt::join(result.ref_only_parts, ", "),
                                             fmt::join(result.test_only_parts, ", ")));
    }
    return result;
}

Image AbsoluteDifference(const Image& ref, const Image& test, const ChannelPairs& pairs) {
    Image diff = MakeImage(ref.width, ref.height, pairs.names);
    diff.x_origin = ref.x_origin;
    diff.y_origin = ref.y_origin;
    diff.part_name = ref.part_name;
    const std::size_t nc = pairs.names.size();
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x)
            for (std::size_t j = 0; j < nc; ++j)
                diff.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(ref.width) +
                             static_cast<std::size_t>(x)) *
                                nc +
                            j] = std::fabs(ref.At(x, y, pairs.ref_index[j]) -
                                           test.At(x, y, pairs.test_index[j]));
    return diff;
}

std::vector<float> PerPixelMaxError(const Image& ref, const Image& test, const ChannelPairs& pairs,
                                    bool relative) {
    std::vector<float> out(static_cast<std::size_t>(ref.width) *
                           static_cast<std::size_t>(ref.height));
    for (int y = 0; y < ref.height; ++y) {
        for (int x = 0; x < ref.width; ++x) {
            double worst = 0.0;
            for (std::size_t j = 0; j < pairs.names.size(); ++j) {
                const double a = ref.At(x, y, pairs.ref_index[j]);
                const double b = test.At(x, y, pairs.test_index[j]);
                if (!std::isfinite(a) || !std::isfinite(b)) {
                    worst = std::numeric_limits<double>::quiet_NaN();
                    break;
                }
                worst = std::max(worst, relative ? RelativeError(a, b) : std::fabs(a - b));
            }
            out[static_cast<std::size_t>(y) * static_cast<std::size_t>(ref.width) +
                static_cast<std::size_t>(x)] = static_cast<float>(worst);
        }
    }
    return out;
}

}  // namespace smear::image
