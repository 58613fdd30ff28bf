// Running a program (the `ssao` tool) from a test: arguments without a shell, a working folder,
// captured stdout/stderr, a wall-clock limit (a hang is a failure, not a stuck test), and the
// child's peak resident set size from wait4(). Header-only (tests are built from test_*.cpp).
#pragma once

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace ssao::test {

struct ProcessResult {
    int exit_code = -1; // the exit status, or -1 if the process did not exit normally
    int signal = 0;     // the signal that ended it, if any
    bool timed_out = false;
    double max_rss_mib = 0; // peak resident set size of the child
    double seconds = 0;
    std::string out, err;
    std::string describe() const {
        std::ostringstream s;
        s << "exit " << exit_code << (signal ? " signal " + std::to_string(signal) : "")
          << (timed_out ? " (timed out)" : "") << "\nstdout: " << out << "\nstderr: " << err;
        return s.str();
    }
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs `program args...` in `cwd` (empty: the current folder). Output goes through files in
// `scratch` (created if needed), so a large output cannot block the child on a full pipe.
inline ProcessResult run_process(const std::filesystem::path& program,
                                 const std::vector<std::string>& args,
                                 const std::filesystem::path& cwd,
                                 const std::filesystem::path& scratch, double timeout_s = 120) {
    std::filesystem::create_directories(scratch);
    const std::filesystem::path out_path = scratch / "stdout.txt",
                                err_path = scratch / "stderr.txt";
    std::vector<std::string> argv_s;
    argv_s.push_back(program.string());
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string cwd_s = cwd.string(), out_s = out_path.string(), err_s = err_path.string();

    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) { // child: only async-signal-safe calls until exec
        const int o = ::open(out_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(err_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int i = ::open("/dev/null", O_RDONLY);
        if (o < 0 || e < 0 || i < 0) ::_exit(126);
        ::dup2(i, 0);
        ::dup2(o, 1);
        ::dup2(e, 2);
        if (!cwd_s.empty() && ::chdir(cwd_s.c_str()) != 0) ::_exit(126);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    ProcessResult r;
    if (pid < 0) {
        r.err = "fork failed";
        return r;
    }
    int status = 0;
    struct rusage usage {};
    for (;;) {
        const pid_t w = ::wait4(pid, &status, WNOHANG, &usage);
        if (w == pid) break;
        if (w < 0 && errno != EINTR) break;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (elapsed > timeout_s && !r.timed_out) {
            r.timed_out = true;
            ::kill(pid, SIGKILL);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.max_rss_mib = double(usage.ru_maxrss) / 1024.0; // ru_maxrss is in KiB on Linux
    r.out = slurp(out_path);
    r.err = slurp(err_path);
    return r;
}

// The `ssao` tool of this build: $SSAO_TOOL if set, else SSAO_TOOL_PATH if the program was built
// with it, else `tool/ssao` beside the folder of the running test program (build/tests/ssao_tests
// -> build/tool/ssao).
inline std::filesystem::path tool_path() {
    if (const char* env = std::getenv("SSAO_TOOL")) return env;
#ifdef SSAO_TOOL_PATH
    return SSAO_TOOL_PATH;
#endif
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return "ssao";
    return exe.parent_path().parent_path() / "tool" / "ssao";
}

} // namespace ssao::test
