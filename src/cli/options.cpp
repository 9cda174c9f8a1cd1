#include "options.hpp"

namespace tl::cli {

OptionParser& OptionParser::flag(const std::string& name, std::function<void()> on) {
  options_.push_back({name, false, Separate, std::move(on), {}});
  return *this;
}

OptionParser& OptionParser::value(const std::string& name, ValueHandler on, unsigned forms) {
  options_.push_back({name, true, forms, {}, std::move(on)});
  return *this;
}

OptionParser& OptionParser::positional(std::function<void(const std::string&)> on) {
  positional_ = std::move(on);
  return *this;
}

void OptionParser::parse(int argc, char** argv, int first) const {
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    const Option* match = nullptr;
    for (const Option& o : options_)
      if (s == o.name) match = &o;
    if (match) {
      if (!match->takes_value) {
        match->on_flag();
        continue;
      }
      if (i + 1 >= argc) throw UsageError(s + " needs a value");
      match->on_value(s, argv[++i]);
      continue;
    }
    bool done = false;
    for (const Option& o : options_) {
      if (!o.takes_value) continue;
      if ((o.forms & Inline) && s.rfind(o.name + "=", 0) == 0) {
        o.on_value(o.name, s.substr(o.name.size() + 1));
        done = true;
      } else if ((o.forms & Attached) && s.size() > o.name.size() && s.rfind(o.name, 0) == 0 && s[o.name.size()] != '-') {
        o.on_value(o.name, s.substr(o.name.size()));
        done = true;
      }
      if (done) break;
    }
    if (done) continue;
    if (!s.empty() && s[0] == '-') throw UsageError("unknown option '" + s + "'" + context_);
    if (positional_) positional_(s);
  }
}

}  // namespace tl::cli
