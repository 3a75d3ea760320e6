// `smear farm slurm` and `smear farm status`: split a shot across the Slurm
// cluster a studio or lab already runs, and see the state of its frames
// without asking the scheduler.
//
// There is no coordinator: each array task runs `smear render --chunk I/N
// --resume`, so a task renders its own share of the range, and a requeued or
// resubmitted task renders only what is missing, damaged or stale.

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.h"
#include "image/frame_status.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "util/frame_pattern.h"
#include "util/frame_range.h"

#ifndef SMEAR_VERSION
#define SMEAR_VERSION "unknown"
#endif

namespace smear::cli {
namespace {
namespace fs = std::filesystem;

// Settings that change pixels, and so the frames' hash; the farm passes them
// on to every task and checks the frames against them.
struct PixelSettings {
    std::optional<int> spp;
    std::optional<uint64_t> seed;
};

struct SlurmArgs {
    std::string scene;
    std::optional<std::string> frames;
    int tasks = 0;  // 0: one per frame, at most kDefaultMaxTasks
    int cpus_per_task = 0;
    std::optional<std::string> partition;
    std::optional<std::string> time_limit;
    std::optional<std::string> out;
    std::optional<std::string> script;
    PixelSettings pixels;
    bool submit = false;
    bool wait = false;
    double poll_seconds = 5.0;
};

struct StatusArgs {
    std::string pattern;
    std::string frames;
    std::optional<std::string> scene;
    PixelSettings pixels;
    bool json = false;
};

constexpr int kDefaultMaxTasks = 16;

// Single quotes for a POSIX shell: everything literal, ' itself closed and escaped.
std::string ShellQuote(const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string SelfPath() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("cannot find the smear binary's own path (/proc/self/exe)");
    return self.string();
}

// Absolute output pattern: --out is relative to where the user typed it, the
// scene's own `output` to the scene file's folder (as `smear render` reads them).
std::string OutputPattern(const scene::Scene& scene, const std::optional<std::string>& out) {
    fs::path pattern = out ? fs::path(*out) : fs::path(scene.render.output);
    if (pattern.is_relative())
        pattern = (out ? fs::current_path() : fs::path(scene.directory)) / pattern;
    const std::string text = pattern.lexically_normal().string();
    ValidateFramePattern(text);
    return text;
}

FrameRange RangeOf(const scene::Scene& scene, const std::optional<std::string>& frames) {
    if (frames) return ParseFrameRange(*frames);
    return FrameRange{scene.render.first_frame, scene.render.last_frame, 1};
}

std::string ExpectedHash(const scene::Scene& scene, const PixelSettings& pixels) {
    render::RenderOptions options;
    options.spp = pixels.spp;
    options.seed = pixels.seed;
    render::ExrOptions exr;
    exr.version = SMEAR_VERSION;
    return render::SceneSettingsHash(scene, options, exr);
}

// Folders that exist only on the machine that has them: a compute node would
// not see files the submit host put there.
bool IsNodeLocal(const fs::path& path) {
    const std::string p = fs::weakly_canonical(path).string();
    for (const char* local : {"/tmp/", "/var/tmp/", "/dev/shm/", "/run/"})
        if (p.rfind(local, 0) == 0) return true;
    return false;
}

// What the command can check from the submit host, said plainly, with what it
// cannot: whether the compute nodes mount the same paths.
void CheckSharedPaths(const scene::Scene& scene, const std::string& smear,
                      const std::string& pattern) {
    std::vector<std::pair<std::string, fs::path>> inputs = {{"smear binary", smear},
                                                            {"scene", scene.path}};
    for (const scene::Mesh& mesh : scene.meshes)
        if (!mesh.path.empty()) inputs.push_back({"mesh", mesh.path});
    const fs::path out_dir = fs::path(pattern).parent_path();
    inputs.push_back({"output folder", out_dir});
    int local = 0;
    for (const auto& [what, path] : inputs) {
        if (IsNodeLocal(path)) {
            std::fprintf(stderr,
                         "smear: warning: %s %s is in a node-local folder; other nodes will not "
                         "see it\n",
                         what.c_str(), path.string().c_str());
            ++local;
        }
    }
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec || ::access(out_dir.c_str(), W_OK) != 0)
        throw std::runtime_error(
            fmt::format("output folder {} cannot be created or written", out_dir.string()));
    std::fprintf(stderr,
                 "smear: checked: %zu input and output paths exist%s and the output folder is "
                 "writable here; not checked: that every compute node mounts them at the same "
                 "paths\n",
                 inputs.size(), local ? "" : ", none is node-local");
}

std::string SbatchScript(const SlurmArgs& args, const scene::Scene& scene, const FrameRange& range,
                         int tasks, const std::string& smear, const std::string& pattern,
                         const fs::path& log_dir) {
    std::string s = "#!/bin/bash\n";
    s += fmt::format("# Written by `smear farm slurm` for {}.\n", scene.path);
    s += "# Each array task renders its share of the frames; --resume makes a requeued or\n"
         "# resubmitted task render only frames that are missing, damaged or stale.\n";
    s += fmt::format("#SBATCH --job-name=smear-{}\n", fs::path(scene.path).stem().string());
    s += fmt::format("#SBATCH --array=1-{}\n", tasks);
    if (args.cpus_per_task > 0)
        s += fmt::format("#SBATCH --cpus-per-task={}\n", args.cpus_per_task);
    if (args.partition) s += fmt::format("#SBATCH --partition={}\n", *args.partition);
    if (args.time_limit) s += fmt::format("#SBATCH --time={}\n", *args.time_limit);
    s += fmt::format("#SBATCH --output={}/%A_%a.log\n", log_dir.string());
    s += "#SBATCH --open-mode=append\n#SBATCH --requeue\n";
    s += "set -euo pipefail\n";
    std::string command = fmt::format(
        "exec {} render {} --frames {}-{} --frame-step {} "
        "--chunk \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\" --resume --out {} "
        "--threads \"${{SLURM_CPUS_PER_TASK:-0}}\"",
        ShellQuote(smear), ShellQuote(scene.path), range.first, range.last, range.step,
        ShellQuote(pattern));
    if (args.pixels.spp) command += fmt::format(" --spp {}", *args.pixels.spp);
    if (args.pixels.seed) command += fmt::format(" --seed {}", *args.pixels.seed);
    return s + command + "\n";
}

// Runs argv, returning its exit status and standard output.
std::pair<int, std::string> Run(const std::vector<std::string>& argv) {
    std::string command;
    for (const std::string& a : argv) command += (command.empty() ? "" : " ") + ShellQuote(a);
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot run " + argv.front());
    std::string out;
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

bool OnPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return false;
    std::string dirs = path;
    for (size_t start = 0; start <= dirs.size();) {
        const size_t end = std::min(dirs.find(':', start), dirs.size());
        const fs::path candidate = fs::path(dirs.substr(start, end - start)) / program;
        if (::access(candidate.c_str(), X_OK) == 0) return true;
        start = end + 1;
    }
    return false;
}

struct Tally {
    int complete = 0, missing = 0, damaged = 0, stale = 0;
    bool AllComplete() const { return missing + damaged + stale == 0; }
};

Tally Count(const std::vector<image::FrameStatus>& statuses) {
    Tally t;
    for (const image::FrameStatus& s : statuses) {
        switch (s.state) {
            case image::FrameState::Complete:
                ++t.complete;
                break;
            case image::FrameState::Missing:
                ++t.missing;
                break;
            case image::FrameState::Damaged:
                ++t.damaged;
                break;
            case image::FrameState::Stale:
                ++t.stale;
                break;
        }
    }
    return t;
}

std::vector<image::FrameStatus> CheckFrames(const std::string& pattern, const FrameRange& range,
                                            const std::optional<std::string>& expected_hash) {
    const std::vector<int> frames = FramesOf(range);
    std::vector<std::string> paths;
    paths.reserve(frames.size());
    for (int f : frames) paths.push_back(ExpandFramePattern(pattern, f));
    return image::CheckFrameFiles(frames, paths, expected_hash);
}

// Frames that still need rendering, grouped by the array task that owns them,
// so the user knows which tasks to resubmit.
void ReportUnfinished(const std::vector<image::FrameStatus>& statuses, const FrameRange& range,
                      int tasks) {
    for (int task = 1; task <= tasks; ++task) {
        const std::vector<int> owned = FramesOfChunk(range, Chunk{task, tasks});
        std::string frames;
        for (const image::FrameStatus& s : statuses) {
            if (s.state == image::FrameState::Complete) continue;
            if (std::find(owned.begin(), owned.end(), s.frame) == owned.end()) continue;
            frames += fmt::format("{}{} ({})", frames.empty() ? "" : ", ", s.frame,
                                  image::FrameStateName(s.state));
        }
        if (!frames.empty()) std::printf("  task %d: %s\n", task, frames.c_str());
    }
}

void FarmSlurm(const SlurmArgs& args) {
    const scene::Scene scene = scene::LoadScene(args.scene);
    for (const Diagnostic& w : scene.warnings) std::fprintf(stderr, "%s\n", w.ToString().c_str());
    const FrameRange range = RangeOf(scene, args.frames);
    const int frame_count = static_cast<int>(FramesOf(range).size());
    if (frame_count == 0) throw std::invalid_argument("--frames selects no frames");
    const int tasks = args.tasks > 0 ? args.tasks : std::min(frame_count, kDefaultMaxTasks);
    if (tasks > frame_count)
        std::fprintf(stderr,
                     "smear: warning: %d tasks for %d frames: %d tasks will have nothing to do\n",
                     tasks, frame_count, tasks - frame_count);

    const std::string smear = SelfPath();
    const std::string pattern = OutputPattern(scene, args.out);
    CheckSharedPaths(scene, smear, pattern);

    const fs::path farm_dir = fs::path(pattern).parent_path() / "farm";
    const fs::path log_dir = farm_dir / "logs";
    fs::create_directories(log_dir);
    const fs::path script = args.script
                                ? fs::absolute(*args.script)
                                : farm_dir / (fs::path(scene.path).stem().string() + ".sbatch");
    {
        const fs::path temp = script.string() + ".tmp";
        std::ofstream file(temp, std::ios::trunc);
        file << SbatchScript(args, scene, range, tasks, smear, pattern, log_dir);
        if (!file.flush()) throw std::runtime_error("cannot write " + temp.string());
        file.close();
        fs::permissions(temp, fs::perms::owner_exec, fs::perm_options::add);
        fs::rename(temp, script);
    }
    std::printf("%s\n",
                fmt::format("sbatch script: {} ({} tasks, frames {}-{}, logs in {})",
                            script.string(), tasks, range.first, range.last, log_dir.string())
                    .c_str());
    if (!args.submit) {
        std::printf("submit it with: sbatch %s\n", ShellQuote(script.string()).c_str());
        return;
    }
    if (!OnPath("sbatch"))
        throw std::runtime_error("--submit needs Slurm's sbatch, which is not on PATH");
    const auto [status, out] = Run({"sbatch", "--parsable", script.string()});
    if (status != 0) throw std::runtime_error("sbatch failed: " + out);
    const std::string job = out.substr(0, out.find_first_of(";\n"));
    std::printf("submitted job %s\n", job.c_str());
    std::fflush(stdout);
    if (!args.wait) return;

    // Without accounting, a finished job simply leaves the queue; the frames
    // on disk are the record of what it did.
    while (true) {
        const auto [q_status, q_out] =
            Run({"squeue", "--noheader", "--jobs", job, "--format", "%i"});
        if (q_status != 0 || q_out.find_first_not_of(" \n") == std::string::npos) break;
        std::this_thread::sleep_for(std::chrono::duration<double>(args.poll_seconds));
    }
    const std::vector<image::FrameStatus> statuses =
        CheckFrames(pattern, range, ExpectedHash(scene, args.pixels));
    const Tally t = Count(statuses);
    std::printf("job %s finished: %d of %zu frames done, %d missing, %d damaged, %d stale\n",
                job.c_str(), t.complete, statuses.size(), t.missing, t.damaged, t.stale);
    if (!t.AllComplete()) {
        ReportUnfinished(statuses, range, tasks);
        std::printf("resubmit with: sbatch %s (tasks render only what is not done)\n",
                    ShellQuote(script.string()).c_str());
        SetExitCode(1);
    }
}

void FarmStatus(const StatusArgs& args) {
    const FrameRange range = ParseFrameRange(args.frames);
    ValidateFramePattern(args.pattern);
    std::optional<std::string> expected;
    if (args.scene) expected = ExpectedHash(scene::LoadScene(*args.scene), args.pixels);
    const std::vector<image::FrameStatus> statuses = CheckFrames(args.pattern, range, expected);
    const Tally t = Count(statuses);
    if (args.json) {
        std::string frames;
        for (const image::FrameStatus& s : statuses)
            frames += fmt::format("{}\n  {{\"frame\":{},\"state\":\"{}\",\"path\":\"{}\"}}",
                                  frames.empty() ? "" : ",", s.frame,
                                  image::FrameStateName(s.state), s.path);
        std::printf(
            "{\"complete\":%d,\"missing\":%d,\"damaged\":%d,\"stale\":%d,\"frames\":[%s\n]}\n",
            t.complete, t.missing, t.damaged, t.stale, frames.c_str());
    } else {
        for (const image::FrameStatus& s : statuses) {
            std::printf("%s\n",
                        fmt::format("{:>6} {:<8} {}{}", s.frame, image::FrameStateName(s.state),
                                    s.path, s.detail.empty() ? "" : ": " + s.detail)
                            .c_str());
        }
        std::printf("%d of %zu frames complete, %d missing, %d damaged, %d stale\n", t.complete,
                    statuses.size(), t.missing, t.damaged, t.stale);
    }
    if (!t.AllComplete()) SetExitCode(1);
}

void AddPixelOptions(CLI::App* cmd, PixelSettings* pixels) {
    cmd->add_option("--spp", pixels->spp, "Samples per pixel, if the render overrides the scene's")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--seed", pixels->seed, "Sampler seed, if the render overrides the scene's");
}

void AddFarmCommand(CLI::App& app) {
    CLI::App* farm = app.add_subcommand(
        "farm", "Render a shot on a cluster scheduler (Slurm) and check the state of its frames.");
    farm->require_subcommand(1);

    CLI::App* slurm = farm->add_subcommand(
        "slurm",
        "Write an sbatch array-job script that splits the frame range into --tasks chunks (each "
        "task runs `smear render --chunk I/N --resume`), and optionally submit it and wait.");
    auto s = std::make_shared<SlurmArgs>();
    slurm->add_option("SCENE", s->scene, "The scene file (on a path every node sees)")->required();
    slurm->add_option("--frames", s->frames, "Frame range A-B (default: the scene's frames)");
    slurm
        ->add_option(
            "--tasks", s->tasks,
            fmt::format("Array tasks (default: one per frame, at most {})", kDefaultMaxTasks))
        ->check(CLI::PositiveNumber);
    slurm
        ->add_option("--cpus-per-task", s->cpus_per_task,
                     "CPUs Slurm gives each task (default: Slurm's)")
        ->check(CLI::PositiveNumber);
    slurm->add_option("--partition", s->partition, "Slurm partition");
    slurm->add_option("--time", s->time_limit,
                      "Time limit per task, in Slurm's format (e.g. 2:00:00)");
    slurm->add_option("--out", s->out, "Output pattern (default: the scene's output)");
    slurm->add_option("--script", s->script,
                      "Where to write the script (default: farm/SCENE.sbatch beside the output)");
    AddPixelOptions(slurm, &s->pixels);
    slurm->add_flag("--submit", s->submit, "Submit the script with sbatch and print the job id");
    slurm->add_flag("--wait", s->wait,
                    "With --submit: wait for the job, then report frames done, missing, damaged "
                    "and stale (exit 1 unless all are done)");
    slurm->add_option("--poll-seconds", s->poll_seconds, "How often --wait asks squeue")
        ->check(CLI::PositiveNumber);
    slurm->callback([s]() {
        if (s->wait && !s->submit) throw CLI::ValidationError("--wait", "needs --submit");
        FarmSlurm(*s);
    });

    CLI::App* status = farm->add_subcommand(
        "status",
        "List complete, missing, damaged and stale frames of a render from the files alone "
        "(exit 0 when every frame is complete, 1 otherwise).");
    auto st = std::make_shared<StatusArgs>();
    status->add_option("PATTERN", st->pattern, "Output pattern, e.g. out/shot.####.exr")
        ->required();
    status->add_option("--frames", st->frames, "Frame range A-B")->required();
    status->add_option(
        "--scene", st->scene,
        "Check frames against this scene's hash (default: the hash most frames carry)");
    AddPixelOptions(status, &st->pixels);
    status->add_flag("--json", st->json, "Machine-readable output");
    status->callback([st]() { FarmStatus(*st); });
}

}  // namespace

static CommandRegistrar reg(70, &AddFarmCommand);

}  // namespace smear::cli
