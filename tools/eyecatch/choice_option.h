#pragma once
// A command-line option whose value is one of a closed set (core/choice.h): the text must be one of
// the enum's names (a bad one exits 2 with the list), and the command sees the enum.

#include <initializer_list>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/choice.h"

namespace eyecatch::tools {

// `allowed`: the enumerators this option accepts (default: every one).
template <typename E>
CLI::Option* AddChoice(CLI::App& cmd, const std::string& name, E* value, const std::string& help,
                       std::initializer_list<E> allowed = {}) {
  std::vector<E> accepted(allowed);
  if (accepted.empty()) {
    for (std::size_t i = 0; i < ChoiceNames<E>::kNames.size(); ++i) accepted.push_back(static_cast<E>(i));
  }
  std::string list;
  for (E e : accepted) list += (list.empty() ? "" : " | ") + ToString(e);
  // CLI11 then reads the enum from its number.
  CLI::Validator to_enum(
      [accepted, list](std::string& text) -> std::string {
        for (E e : accepted) {
          if (ToString(e) == text) {
            text = std::to_string(static_cast<int>(e));
            return "";
          }
        }
        return "'" + text + "' is not one of " + list;
      },
      list);
  return cmd.add_option(name, *value, help)->transform(to_enum)->type_name("TEXT");
}

}  // namespace eyecatch::tools
