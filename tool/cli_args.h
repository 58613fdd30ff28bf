// Strict parsing of command-line values: the whole text must be a number in range.
#pragma once

#include <string>
#include <vector>

namespace ssao::cli {

int parse_int(const std::string& option, const std::string& text, int lo, int hi);
float parse_float(const std::string& option, const std::string& text, float lo, float hi);

// Walks argv; `value()` takes the argument after the current option or throws naming it.
class Args {
  public:
    Args(int argc, char** argv, int first);
    bool done() const { return i_ >= args_.size(); }
    const std::string& next() { return args_[i_++]; }
    const std::string& value(const std::string& option);

  private:
    std::vector<std::string> args_;
    size_t i_ = 0;
};

} // namespace ssao::cli
