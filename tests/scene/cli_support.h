#pragma once
// Helpers for tests that drive the smear binary.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "util/test_temp_dir.h"

namespace smear::test {

struct RunResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};

inline std::string ReadFile(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// A TempDir holding meshes/tri.obj, the one-triangle mesh the tests' scenes
// name, so a scene written into it renders as it is.
class SceneDir : public TempDir {
public:
    explicit SceneDir(std::string_view tag) : TempDir(tag) {
        Write("meshes/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    }
};

// Runs a shell command line that sends its stderr to `err_file`, capturing
// stdout, the exit code and then that file.
inline RunResult RunCommandLine(const std::string& command, const std::filesystem::path& err_file) {
    RunResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return result;
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.err = ReadFile(err_file);
    return result;
}

// Runs `smear ARGS` (ARGS already shell-quoted) and captures both streams.
inline RunResult RunSmear(const std::string& args, const TempDir& dir) {
    const std::filesystem::path err_file = dir.path() / "stderr.txt";
    return RunCommandLine(
        std::string(SMEAR_BINARY_DIR) + "/bin/smear " + args + " 2>" + err_file.string(), err_file);
}

inline std::string Quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// Starts args[0] (a path) with `args` in the background in `cwd`, stderr
// into `err`, stdout discarded: for tests that signal a running render.
// Returns the child's pid (waitpid it), or -1 when fork fails.
inline pid_t StartInBackground(const std::vector<std::string>& args,
                               const std::filesystem::path& cwd, const std::filesystem::path& err) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(cwd.c_str()) != 0) _exit(127);
        const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        const int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        std::vector<char*> argv;
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

}  // namespace smear::test
