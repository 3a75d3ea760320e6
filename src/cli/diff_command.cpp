// `smear diff REF TEST`: compare two images, or two directories of frames,
// idiff-style (see docs/diff.md and image/compare.h for the semantics).
// Exit codes: 0 pass, 1 warn, 2 fail, 3 size/channel mismatch, 4 file error.

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/output_guard.h"
#include "image/compare.h"
#include "image/heatmap.h"
#include "image/image_io.h"

namespace smear::cli {
namespace {

namespace fs = std::filesystem;
using image::CompareOptions;
using image::CompareResult;
using image::ErrorStats;
using image::FileCompareResult;
using image::Image;
using image::Status;
using nlohmann::json;

struct DiffArgs {
    std::string ref;
    std::string test;
    CompareOptions compare;
    std::vector<std::string> channels;
    bool noise_aware = false;
    bool no_noise_aware = false;
    bool json = false;
    bool no_ssim = false;
    std::string diff_image;
    std::string heatmap;
    double heatmap_max = 0.0;
    std::int64_t max_image_mb = 4096;
};

// ---------------------------------------------------------------- formatting

std::string Num(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{:.4g}", v);
}

// JSON has no Inf/NaN; they are written as the strings "inf", "-inf", "nan".
json JNum(double v) {
    if (std::isfinite(v)) return v;
    return Num(v);
}

std::string Location(const image::PixelLocation& at) {
    if (at.x < 0) return "-";
    return fmt::format("({},{}) {}", at.x, at.y, at.channel);
}

json JLocation(const image::PixelLocation& at) {
    if (at.x < 0 && at.channel.empty()) return nullptr;
    json j = {{"channel", at.channel}};
    j["x"] = at.x < 0 ? json(nullptr) : json(at.x);
    j["y"] = at.y < 0 ? json(nullptr) : json(at.y);
    return j;
}

json JStats(const ErrorStats& s) {
    return {
        {"values", s.values},
        {"mean_error", JNum(s.mean_error)},
        {"rms_error", JNum(s.rms_error)},
        {"psnr", JNum(s.psnr)},
        {"max_error", JNum(s.max_error)},
        {"max_at", JLocation(s.max_at)},
        {"ref_at_max", JNum(s.ref_at_max)},
        {"test_at_max", JNum(s.test_at_max)},
        {"max_relative_error", JNum(s.max_relative_error)},
        {"max_relative_at", JLocation(s.max_relative_at)},
        {"warn_count", s.warn_count},
        {"warn_percent", s.warn_percent},
        {"fail_count", s.fail_count},
        {"fail_percent", s.fail_percent},
        {"test_nan", s.test_nan},
        {"test_inf", s.test_inf},
        {"ref_nan", s.ref_nan},
        {"ref_inf", s.ref_inf},
        {"first_test_nonfinite", JLocation(s.first_test_nonfinite)},
        {"ssim", s.ssim ? JNum(*s.ssim) : json(nullptr)},
    };
}

json JPart(const CompareResult& p) {
    json channels = json::array();
    for (const auto& ch : p.channels) {
        json c = JStats(ch.stats);
        c["name"] = ch.name;
        c["noise_tested"] = ch.noise_tested;
        if (ch.noise_tested) {
            c["mean_z"] = JNum(ch.mean_z);
            c["mean_p"] = JNum(ch.mean_p);
        }
        channels.push_back(std::move(c));
    }
    json j = {
        {"index", p.part_index},
        {"name", p.part_name},
        {"width", p.width},
        {"height", p.height},
        {"status", image::StatusName(p.status)},
        {"reasons", p.reasons},
        {"channels", std::move(channels)},
        {"overall", JStats(p.overall)},
        {"ref_only_channels", p.ref_only_channels},
        {"test_only_channels", p.test_only_channels},
        {"no_variance_channels", p.no_variance_channels},
    };
    const auto& n = p.noise;
    j["noise"] = {{"performed", n.performed}};
    if (n.performed) {
        j["noise"].update({
            {"variance_source", n.variance_source},
            {"pixel_tests", n.pixel_tests},
            {"mean_tests", n.mean_tests},
            {"alpha", n.alpha},
            {"sidak_level", JNum(n.sidak_level)},
            {"min_p", JNum(n.min_p)},
            {"z_at_min", JNum(n.z_at_min)},
            {"min_p_at", JLocation(n.min_p_at)},
            {"significant", n.significant},
            {"zero_variance_values", n.zero_variance_values},
            {"zero_variance_failures", n.zero_variance_failures},
            {"passed", n.passed},
        });
    }
    return j;
}

json JOptions(const DiffArgs& a) {
    const auto& t = a.compare.thresholds;
    return {{"fail", JNum(t.fail)},
            {"fail_percent", JNum(t.fail_percent)},
            {"hard_fail", JNum(t.hard_fail)},
            {"warn", JNum(t.warn)},
            {"warn_percent", JNum(t.warn_percent)},
            {"relative", t.relative},
            {"alpha", a.compare.alpha},
            {"noise_aware", a.compare.noise == image::NoiseMode::On    ? "on"
                            : a.compare.noise == image::NoiseMode::Off ? "off"
                                                                       : "auto"},
            {"channels", a.channels}};
}

// The result of comparing one file pair, including a file error.
struct PairOutcome {
    Status status = Status::Pass;
    std::string error;  // set for FileError from reading or writing
    FileCompareResult result;
};

std::vector<std::string> AllReasons(const PairOutcome& o) {
    std::vector<std::string> reasons;
    if (!o.error.empty()) reasons.push_back(o.error);
    for (const auto& r : o.result.reasons) reasons.push_back(r);
    const bool multi = o.result.parts.size() > 1;
    for (const auto& p : o.result.parts)
        for (const auto& r : p.reasons)
            reasons.push_back(
                multi ? fmt::format(
                            "part {}: {}",
                            p.part_name.empty() ? fmt::format("#{}", p.part_index) : p.part_name, r)
                      : r);
    return reasons;
}

json JPair(const std::string& ref, const std::string& test, const PairOutcome& o) {
    json parts = json::array();
    for (const auto& p : o.result.parts) parts.push_back(JPart(p));
    json j = {{"ref", ref},
              {"test", test},
              {"status", image::StatusName(o.status)},
              {"exit_code", image::ExitCode(o.status)},
              {"reasons", AllReasons(o)},
              {"parts", std::move(parts)},
              {"ref_only_parts", o.result.ref_only_parts},
              {"test_only_parts", o.result.test_only_parts}};
    if (!o.error.empty()) j["error"] = o.error;
    return j;
}

std::string Upper(const char* s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return out;
}

std::string StatsRow(const std::string& name, const ErrorStats& s, const char* suffix) {
    return fmt::format(
        "  {:<12} {:>10} {:>10} {:>8} {:>10}  {:<16} {:>7} {:>7} {:>5} {:>5} {:>7}{}\n", name,
        Num(s.mean_error), Num(s.rms_error), Num(s.psnr), Num(s.max_error),
        Location(s.max_at).substr(0, s.max_at.x < 0 ? 1 : std::string::npos),
        fmt::format("{}", s.warn_count), fmt::format("{}", s.fail_count), s.test_nan, s.test_inf,
        s.ssim ? fmt::format("{:.4f}", *s.ssim) : "-", suffix);
}

std::string TextReport(const DiffArgs& a, const PairOutcome& o) {
    std::string out = fmt::format("REF  {}\nTEST {}\n", a.ref, a.test);
    const auto& t = a.compare.thresholds;
    for (const auto& p : o.result.parts) {
        out += fmt::format(
            "part {}{}: {}x{}, {} error, fail {:g} ({:g}%) warn {:g} ({:g}%) hardfail {}\n",
            p.part_index, p.part_name.empty() ? "" : fmt::format(" \"{}\"", p.part_name), p.width,
            p.height, t.relative ? "relative" : "absolute", t.fail, t.fail_percent, t.warn,
            t.warn_percent, Num(t.hard_fail));
        if (p.noise.performed)
            out += "  gating: Z-test for (z-tested) channels, thresholds for the others, hardfail "
                   "and NaN/Inf for all\n";
        if (!p.channels.empty()) {
            out += fmt::format(
                "  {:<12} {:>10} {:>10} {:>8} {:>10}  {:<16} {:>7} {:>7} {:>5} {:>5} {:>7}\n",
                "channel", "mean", "rms", "psnr", "max", "at (x,y)", ">warn", ">fail", "nan", "inf",
                "ssim");
            for (const auto& ch : p.channels)
                out += StatsRow(ch.name, ch.stats, ch.noise_tested ? "  (z-tested)" : "");
            out += StatsRow("all", p.overall, "  (counts: pixels)");
            out += fmt::format("  over warn: {} pixels ({:.4g}%), over fail: {} pixels ({:.4g}%)\n",
                               p.overall.warn_count, p.overall.warn_percent, p.overall.fail_count,
                               p.overall.fail_percent);
        }
        if (p.noise.performed) {
            const auto& n = p.noise;
            out += fmt::format(
                "  noise-aware: variance {}, {} pixel + {} mean tests, min p {} (z {}) at {}, "
                "Sidak level {} (alpha {:g}): {}\n",
                n.variance_source, n.pixel_tests, n.mean_tests, Num(n.min_p), Num(n.z_at_min),
                n.min_p_at.x < 0 ? fmt::format("mean of {}", n.min_p_at.channel)
                                 : Location(n.min_p_at),
                Num(n.sidak_level), n.alpha, n.passed ? "pass" : "FAIL");
            for (const auto& ch : p.channels)
                if (ch.noise_tested)
                    out += fmt::format("    {} mean difference z {} (p {})\n", ch.name,
                                       Num(ch.mean_z), Num(ch.mean_p));
        }
        if (!p.ref_only_channels.empty())
            out += fmt::format("  not compared, only in REF: {}\n",
                               fmt::join(p.ref_only_channels, ","));
        if (!p.no_variance_channels.empty())
            out += fmt::format(
                "  not compared, no variance channel (name them with --channels to threshold-test "
                "them): {}\n",
                fmt::join(p.no_variance_channels, ","));
        if (!p.test_only_channels.empty())
            out += fmt::format("  not compared, only in TEST: {}\n",
                               fmt::join(p.test_only_channels, ","));
    }
    if (!o.result.ref_only_parts.empty())
        out += fmt::format("parts only in REF (not compared): {}\n",
                           fmt::join(o.result.ref_only_parts, ", "));
    if (!o.result.test_only_parts.empty())
        out += fmt::format("parts only in TEST (not compared): {}\n",
                           fmt::join(o.result.test_only_parts, ", "));
    out += fmt::format("{} (exit {})\n", Upper(image::StatusName(o.status)),
                       image::ExitCode(o.status));
    for (const auto& r : AllReasons(o)) out += fmt::format("  {}\n", r);
    return out;
}

// ---------------------------------------------------------------- running

// Writes the diff image (all compared parts) and the heatmap (first compared
// part). Returns an error message, empty on success.
std::string WriteOutputs(const DiffArgs& a, const std::vector<Image>& ref,
                         const std::vector<Image>& test, const FileCompareResult& result,
                         const std::string& diff_path, const std::string& heatmap_path) {
    std::vector<Image> diffs;
    const Image* heat_ref = nullptr;
    const Image* heat_test = nullptr;
    image::ChannelPairs heat_pairs;
    for (const auto& [ri, ti] : image::MatchParts(ref, test)) {
        const Image& r = ref[static_cast<std::size_t>(ri)];
        const Image& t = test[static_cast<std::size_t>(ti)];
        // The channels the comparison used (noise-aware mode may skip some).
        const auto part = std::find_if(result.parts.begin(), result.parts.end(),
                                       [&](const CompareResult& p) { return p.part_index == ri; });
        if (part == result.parts.end() || part->channels.empty()) continue;
        std::vector<std::string> names;
        for (const auto& ch : part->channels) names.push_back(ch.name);
        const image::ChannelPairs pairs = image::SelectChannels(r, t, names);
        if (!pairs.error.empty()) continue;
        diffs.push_back(image::AbsoluteDifference(r, t, pairs));
        if (diffs.back().part_name.empty() && ref.size() > 1)
            diffs.back().part_name = fmt::format("part{}", ri);
        if (!heat_ref) {
            heat_ref = &r;
            heat_test = &t;
            heat_pairs = pairs;
        }
    }
    if (diffs.empty()) {
        if (!diff_path.empty() || !heatmap_path.empty())
            std::fprintf(
                stderr, "smear diff: note: nothing comparable, no diff image or heatmap written\n");
        return {};
    }
    try {
        if (!diff_path.empty()) image::WriteFloatExr(diff_path, diffs);
        if (!heatmap_path.empty()) {
            const bool rel = a.compare.thresholds.relative;
            image::HeatmapOptions options;
            options.scale_max = a.heatmap_max;
            options.title = rel ? "rel. error" : "|REF-TEST|";
            image::WriteHeatmapPng(heatmap_path,
                                   image::PerPixelMaxError(*heat_ref, *heat_test, heat_pairs, rel),
                                   heat_ref->width, heat_ref->height, options);
        }
    } catch (const image::ImageWriteError& e) {
        return e.what();
    }
    return {};
}

PairOutcome ComparePair(const DiffArgs& a, const std::string& ref_path,
                        const std::string& test_path, const std::string& diff_path,
                        const std::string& heatmap_path) {
    PairOutcome o;
    const image::ReadLimits limits{a.max_image_mb, 1024};
    std::vector<Image> ref, test;
    try {
        ref = image::ReadImageParts(ref_path, limits);
        test = image::ReadImageParts(test_path, limits);
    } catch (const image::ImageReadError& e) {
        o.status = Status::FileError;
        o.error = e.what();
        return o;
    }
    o.result = image::CompareFiles(ref, test, a.compare);
    o.status = o.result.status;
    const std::string write_error = WriteOutputs(a, ref, test, o.result, diff_path, heatmap_path);
    if (!write_error.empty()) {
        o.status = Status::FileError;
        o.error = write_error;
    }
    return o;
}

// The last run of digits in a file name (without extension): render.0042.exr -> 42.
std::optional<long long> FrameNumber(const fs::path& file) {
    const std::string stem = file.stem().string();
    std::size_t end = stem.size();
    while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
    if (begin == end || end - begin > 18) return std::nullopt;
    return std::stoll(stem.substr(begin, end - begin));
}

struct FrameList {
    std::map<long long, fs::path> frames;
    std::string error;
};

// Numbered files in `dir` with an extension smear reads. Only a numbered
// file that is not *.exr asks OpenImageIO about its extension (loading the
// plugin), so a folder of EXR frames never loads it.
FrameList ListFrames(const fs::path& dir) {
    FrameList list;
    std::map<long long, std::vector<std::string>> clashes;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (!entry.is_regular_file()) continue;
        std::string ext = entry.path().extension().string();
        if (ext.empty()) continue;
        ext = ext.substr(1);
        const auto number = FrameNumber(entry.path());
        if (!number) continue;
        try {
            if (!image::IsReadableImageExtension(ext, entry.path().string())) continue;
        } catch (const std::exception& e) {
            list.error = e.what();
            return list;
        }
        auto [it, inserted] = list.frames.emplace(*number, entry.path());
        if (!inserted) clashes[*number].push_back(entry.path().filename().string());
    }
    if (ec) list.error = fmt::format("{}: cannot list directory: {}", dir.string(), ec.message());
    for (const auto& [number, names] : clashes) {
        std::vector<std::string> all = names;
        all.push_back(list.frames[number].filename().string());
        std::sort(all.begin(), all.end());
        list.error = fmt::format("{}: frame {} is ambiguous: {}", dir.string(), number,
                                 fmt::join(all, ", "));
        break;
    }
    if (list.error.empty() && list.frames.empty())
        list.error = fmt::format("{}: no numbered image files found", dir.string());
    return list;
}

// The figures for a one-line summary: the worst part (first among equals).
const CompareResult* WorstPart(const FileCompareResult& r) {
    const CompareResult* worst = nullptr;
    for (const auto& p : r.parts)
        if (!worst || static_cast<int>(p.status) > static_cast<int>(worst->status)) worst = &p;
    return worst;
}

int RunSequence(const DiffArgs& a) {
    const FrameList ref = ListFrames(a.ref);
    const FrameList test = ListFrames(a.test);
    for (const std::string& error : {ref.error, test.error}) {
        if (error.empty()) continue;
        std::fprintf(stderr, "smear diff: error: %s\n", error.c_str());
        if (a.json)
            std::printf("%s\n", json({{"mode", "sequence"},
                                      {"ref", a.ref},
                                      {"test", a.test},
                                      {"status", "file_error"},
                                      {"exit_code", 4},
                                      {"error", error}})
                                    .dump(2)
                                    .c_str());
        return image::ExitCode(Status::FileError);
    }
    for (const std::string& dir : {a.diff_image, a.heatmap}) {
        std::error_code ec;
        if (!dir.empty()) fs::create_directories(dir, ec);
    }

    std::set<long long> numbers;
    for (const auto& [n, p] : ref.frames) numbers.insert(n);
    for (const auto& [n, p] : test.frames) numbers.insert(n);
    Status overall = Status::Pass;
    std::map<Status, int> counts;
    std::vector<long long> missing_in_test, missing_in_ref;
    json frames = json::array();
    for (long long n : numbers) {
        const auto r = ref.frames.find(n);
        const auto t = test.frames.find(n);
        if (r == ref.frames.end() || t == test.frames.end()) {
            const bool no_test = t == test.frames.end();
            (no_test ? missing_in_test : missing_in_ref).push_back(n);
            overall = Worse(overall, Status::Fail);
            const std::string present = (no_test ? r->second : t->second).string();
            if (a.json)
                frames.push_back({{"frame", n},
                                  {"status", "fail"},
                                  {"exit_code", 2},
                                  {"missing_in", no_test ? "test" : "ref"},
                                  {no_test ? "ref" : "test", present}});
            else
                std::printf("frame %-6lld FAIL      missing in %s (%s has %s)\n", n,
                            no_test ? "TEST" : "REF", no_test ? "REF" : "TEST", present.c_str());
            continue;
        }
        const std::string name = t->second.stem().string();
        const std::string diff_path =
            a.diff_image.empty() ? "" : (fs::path(a.diff_image) / (name + ".diff.exr")).string();
        const std::string heat_path =
            a.heatmap.empty() ? "" : (fs::path(a.heatmap) / (name + ".heatmap.png")).string();
        const PairOutcome o =
            ComparePair(a, r->second.string(), t->second.string(), diff_path, heat_path);
        overall = Worse(overall, o.status);
        ++counts[o.status];
        if (a.json) {
            json j = JPair(r->second.string(), t->second.string(), o);
            j["frame"] = n;
            frames.push_back(std::move(j));
            continue;
        }
        std::string line =
            fmt::format("frame {:<6} {:<9} {}", n, Upper(image::StatusName(o.status)),
                        t->second.filename().string());
        if (const CompareResult* w = WorstPart(o.result); w && !w->channels.empty())
            line += fmt::format(
                "  rms {} max {} at {}  >fail {:.4g}%{}", Num(w->overall.rms_error),
                Num(w->overall.max_error), Location(w->overall.max_at), w->overall.fail_percent,
                w->overall.ssim ? fmt::format("  ssim {:.4f}", *w->overall.ssim) : "");
        const auto reasons = AllReasons(o);
        if (o.status != Status::Pass && !reasons.empty()) line += "  -- " + reasons.front();
        std::printf("%s\n", line.c_str());
    }

    auto list = [](const std::vector<long long>& v) {
        return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ","));
    };
    if (a.json) {
        json j = {{"mode", "sequence"},
                  {"ref", a.ref},
                  {"test", a.test},
                  {"status", image::StatusName(overall)},
                  {"exit_code", image::ExitCode(overall)},
                  {"options", JOptions(a)},
                  {"frames", std::move(frames)},
                  {"missing_in_test", missing_in_test},
                  {"missing_in_ref", missing_in_ref},
                  {"counts",
                   {{"pass", counts[Status::Pass]},
                    {"warn", counts[Status::Warn]},
                    {"fail", counts[Status::Fail]},
                    {"mismatch", counts[Status::Mismatch]},
                    {"file_error", counts[Status::FileError]}}}};
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf(
            "summary: %zu frames compared: %d pass, %d warn, %d fail, %d mismatch, %d file error; "
            "missing in TEST: %s; missing in REF: %s\n%s (exit %d)\n",
            numbers.size() - missing_in_test.size() - missing_in_ref.size(), counts[Status::Pass],
            counts[Status::Warn], counts[Status::Fail], counts[Status::Mismatch],
            counts[Status::FileError], list(missing_in_test).c_str(), list(missing_in_ref).c_str(),
            Upper(image::StatusName(overall)).c_str(), image::ExitCode(overall));
    }
    return image::ExitCode(overall);
}

int RunDiff(DiffArgs a) {
    a.compare.channels = a.channels;
    a.compare.compute_ssim = !a.no_ssim;
    a.compare.noise = a.no_noise_aware ? image::NoiseMode::Off
                      : a.noise_aware  ? image::NoiseMode::On
                                       : image::NoiseMode::Auto;
    std::error_code ec;
    const bool ref_dir = fs::is_directory(a.ref, ec);
    const bool test_dir = fs::is_directory(a.test, ec);
    if (ref_dir && test_dir) return RunSequence(a);

    PairOutcome o;
    if (ref_dir != test_dir) {
        o.status = Status::FileError;
        o.error = fmt::format("{} is a directory but {} is not: give two files or two directories",
                              ref_dir ? a.ref : a.test, ref_dir ? a.test : a.ref);
    } else {
        // --diff-image or --heatmap naming an input would destroy it.
        try {
            const InputGuard inputs({{a.ref, "the reference image"}, {a.test, "the test image"}});
            if (!a.diff_image.empty()) inputs.Refuse(a.diff_image, "--diff-image");
            if (!a.heatmap.empty()) inputs.Refuse(a.heatmap, "--heatmap");
        } catch (const std::invalid_argument& e) {
            o.status = Status::FileError;
            o.error = e.what();
        }
        if (o.error.empty()) o = ComparePair(a, a.ref, a.test, a.diff_image, a.heatmap);
    }
    if (!o.error.empty()) std::fprintf(stderr, "smear diff: error: %s\n", o.error.c_str());
    if (a.json) {
        json j = JPair(a.ref, a.test, o);
        j["mode"] = "file";
        j["options"] = JOptions(a);
        std::printf("%s\n", j.dump(2).c_str());
    } else if (o.status != Status::FileError) {
        std::fputs(TextReport(a, o).c_str(), stdout);
    }
    return image::ExitCode(o.status);
}

void AddDiffCommand(CLI::App& app) {
    auto args = std::make_shared<DiffArgs>();
    CLI::App* cmd = app.add_subcommand(
        "diff",
        "Compare two images (or two directories of numbered frames) like idiff.\n"
        "Exit code: 0 pass, 1 warn, 2 fail, 3 size or channel mismatch, 4 file error.\n"
        "See docs/diff.md.");
    cmd->add_option("REF", args->ref, "Reference image, or directory of frames")->required();
    cmd->add_option("TEST", args->test, "Image to check, or directory of frames")->required();
    auto& t = args->compare.thresholds;
    cmd->add_option("--fail", t.fail, "Error above which a value fails")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--failpercent", t.fail_percent,
                    "FAIL when more than this percentage of pixels exceed --fail")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--hardfail", t.hard_fail, "FAIL when any value's error exceeds this")
        ->default_str("inf")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--warn", t.warn, "Error above which a value warns")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--warnpercent", t.warn_percent,
                    "WARN when more than this percentage of pixels exceed --warn")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_flag("--relative", t.relative,
                  "Error is |a-b| / ((|a|+|b|)/2) (idiff's relative error), for HDR values");
    cmd->add_option("--channels", args->channels,
                    "Compare only these channels, comma separated (default: all shared)")
        ->delimiter(',');
    auto* on = cmd->add_flag("--noise-aware", args->noise_aware,
                             "Z-test against REF's <C>.variance channels (default when present)");
    cmd->add_flag("--no-noise-aware", args->no_noise_aware,
                  "Use the thresholds even when REF has variance channels")
        ->excludes(on);
    cmd->add_option("--alpha", args->compare.alpha,
                    "Family-wise significance level of the noise-aware test")
        ->capture_default_str()
        ->check(CLI::Range(1e-300, 0.5));
    cmd->add_flag("--json", args->json, "Print a JSON report instead of text");
    cmd->add_flag("--no-ssim", args->no_ssim, "Skip the SSIM figure (saves time on large images)");
    cmd->add_option("--diff-image", args->diff_image,
                    "Write |REF-TEST| as a float EXR (a directory in sequence mode)");
    cmd->add_option("--heatmap", args->heatmap,
                    "Write a false-colour PNG of the per-pixel max error (a directory in sequence "
                    "mode)");
    cmd->add_option("--heatmap-max", args->heatmap_max,
                    "Error at the top of the heatmap scale (default: the largest error)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-image-mb", args->max_image_mb,
                    "Refuse images whose decoded float pixels exceed this many MB")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    cmd->callback([args] { SetExitCode(RunDiff(*args)); });
}

static CommandRegistrar reg(40, &AddDiffCommand);

}  // namespace
}  // namespace smear::cli
