#include "apps/cli_suggestions.h"

#include <algorithm>
#include <cstdlib>
#include <span>

#include "core/json.h"

namespace lmm {

namespace {

bool is_number(const std::string& word) {
  char* end = nullptr;
  std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0';
}

std::vector<std::string> flag_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& l : option->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : option->get_snames()) names.push_back("-" + s);
  }
  return names;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& names) {
  const std::string best = closest_match(word, std::span<const std::string>(names));
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

}  // namespace

std::string unknown_command(const CLI::App& root, const std::vector<std::string>& args) {
  if (args.empty() || args.front().empty() || args.front()[0] == '-') return {};
  for (const CLI::App* sub : root.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == args.front()) return {};
  return "unknown command '" + args.front() + "'";
}

std::string did_you_mean(const CLI::App& root, const std::vector<std::string>& args) {
  if (args.empty()) return {};
  const std::string& first = args.front();
  std::vector<std::string> commands;
  const CLI::App* command = nullptr;
  for (const CLI::App* sub : root.get_subcommands([](const CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
    if (sub->get_name() == first) command = sub;
  }
  if (first.empty() || first[0] != '-') {
    if (std::find(commands.begin(), commands.end(), first) == commands.end())
      return suggestion(first, commands);
  }
  if (!command) return {};
  std::vector<std::string> names = flag_names(*command);
  const std::vector<std::string> root_names = flag_names(root);
  names.insert(names.end(), root_names.begin(), root_names.end());
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-' || is_number(arg)) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    // "-qo" style short flags stuck together are CLI11's to judge.
    if (name[1] != '-' && name.size() > 2) continue;
    return suggestion(name, names);
  }
  return {};
}

}  // namespace lmm
