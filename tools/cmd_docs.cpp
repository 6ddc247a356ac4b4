// meridian man and meridian completion bash|zsh: the manual page meridian(1) in roff (man(7)
// macros) and the shell completion scripts, rendered from one model of the CLI definition itself
// (every subcommand with its usage, description, positionals and options with their help, the
// values of options that take one of a set) and the one exit-status table (commands.hpp), so that
// neither can drift from --help. Read the page with `meridian man | man -l -`; install it as
// share/man/man1/meridian.1.
#include <fmt/format.h>
#include <regex>
#include <sstream>
#include <utility>

#include "commands.hpp"
#include "meridian/io/text_width.hpp"
#include "meridian/version.hpp"

namespace meridian::cli {

namespace {

// The command-line definition as the man page and the completion scripts render it, read from
// CLI11 once (cli_doc), so that the two say the same.
struct OptionDoc {
  std::vector<std::string> names;  //< dashes included ("-h", "--help"); a positional's name
  bool positional = false, required = false, help = false;
  int min = 0, max = 0;              //< how many values it takes (0: a flag)
  std::string type, value;           //< CLI11's type name ("FLOAT:[0, 1]") and its value's name ("FLOAT")
  std::vector<std::string> choices;  //< the values of a set (CLI::IsMember), else none
  std::string description;
  std::vector<std::vector<std::string>> excludes;  //< the names of each option it excludes
};
struct CommandDoc {
  std::string name, description;
  std::vector<OptionDoc> options;
};
struct CliDoc {
  CommandDoc app;                    //< the program: its name, description and own options
  std::vector<CommandDoc> commands;  //< the subcommands, in the order registered
  std::vector<std::string> names;    //< theirs
};

std::vector<std::string> option_names(const CLI::Option& o) {
  std::vector<std::string> names;
  for (const std::string& n : o.get_snames()) names.push_back("-" + n);
  for (const std::string& n : o.get_lnames()) names.push_back("--" + n);
  return o.nonpositional() ? names : std::vector<std::string>{o.get_name()};
}
CommandDoc command_doc(const CLI::App& cmd) {
  CommandDoc c{cmd.get_name(), cmd.get_description(), {}};
  for (const CLI::Option* o : cmd.get_options()) {
    OptionDoc& d = c.options.emplace_back();
    d.names = option_names(*o);
    d.positional = !o->nonpositional();
    d.required = o->get_required();
    d.help = o == cmd.get_help_ptr();
    d.min = o->get_items_expected_min();
    d.max = o->get_items_expected_max();
    d.type = o->get_type_name();
    // The value's name as --help shows it, without CLI11's range or set: "FLOAT", "TEXT", "UINT".
    d.value = d.type.substr(0, d.type.find_first_of(": "));
    if (d.value.empty()) d.value = "VALUE";
    // The values of an option checked by CLI::IsMember (its type name ends ":{a,b,c}"): "," itself
    // is a choice, so empty items are kept.
    static const std::regex set(R"(:\{([^}]*)\})");
    std::smatch m;
    std::istringstream in(std::regex_search(d.type, m, set) ? m[1].str() : "");
    for (std::string v; std::getline(in, v, ',');) d.choices.push_back(v);
    d.description = o->get_description();
    for (const CLI::Option* x : o->get_excludes()) d.excludes.push_back(option_names(*x));
  }
  return c;
}
CliDoc cli_doc(const CLI::App& app) {
  CliDoc doc{command_doc(app), {}, subcommand_names(app)};
  for (const CLI::App* sub : app.get_subcommands({})) doc.commands.push_back(command_doc(*sub));
  return doc;
}

// Text for a roff text line or a quoted macro argument (groff_char(7), man(7)): a backslash is \e,
// a hyphen-minus \- (so option names copy as typed), a double quote \(dq, every non-ASCII code
// point \[uXXXX]; a comma inside a word gets the break point \: after it (long a,b,c lists); a line
// that would start with . or ' gets \& so it is not read as a request.
std::string roff(std::string_view s) {
  static constexpr std::pair<char, std::string_view> kEscapes[] = {
      {'\\', "\\e"}, {'-', "\\-"}, {'"', "\\(dq"}, {'\n', " "}};
  std::string r;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      std::string_view out(&s[i], 1);
      for (const auto& [from, to] : kEscapes)
        if (s[i] == from) out = to;
      r += out;
      if (c == ',' && i + 1 < s.size() && s[i + 1] != ' ') r += "\\:";
      continue;
    }
    // UTF-8 (the help texts are valid UTF-8, a test keeps them so): one code point, io's decoder.
    const CodePoint cp = decode_utf8(s, i);
    i += cp.bytes - 1;
    r += fmt::format("\\[u{:04X}]", static_cast<unsigned>(cp.value));
  }
  if (!r.empty() && (r[0] == '.' || r[0] == '\'')) r = "\\&" + r;
  return r;
}

std::string bold(std::string_view s) { return "\\fB" + roff(s) + "\\fR"; }
std::string italic(std::string_view s) { return "\\fI" + roff(s) + "\\fR"; }

std::string usage(const CommandDoc& sub, const std::string& program) {
  std::string u = bold(program + " " + sub.name) + " [" + italic("OPTIONS") + "]";
  for (const OptionDoc& o : sub.options)
    if (o.positional) {
      const std::string name = italic(o.names.front()) + (o.max > 1 ? " ..." : "");
      u += " " + (o.required ? name : "[" + name + "]");
    }
  return u;
}

void option_entry(std::ostream& out, const OptionDoc& o) {
  out << ".TP\n";
  if (o.positional) {
    out << italic(o.names.front()) << " (" << roff(o.type) << ")";
  } else {
    std::vector<std::string> names = o.names;
    for (std::string& n : names) n = bold(n);
    out << joined(names, ", ") << (o.max > 0 ? " " + italic(o.type) : "");
  }
  out << "\n" << roff(o.description);
  std::string notes = o.required && !o.positional ? "required" : "";
  for (const std::vector<std::string>& x : o.excludes) {
    std::vector<std::string> xs;
    for (const std::string& n : x)
      if (n.rfind("--", 0) == 0) xs.push_back(n);
    notes += (notes.empty() ? "not with " : "; not with ") + joined(xs, ", ");
  }
  if (!notes.empty()) out << " (" << roff(notes) << ")";
  out << "\n";
}

std::string man_page(const CliDoc& doc) {
  const std::string& program = doc.app.name;
  std::string summary = doc.app.description;
  if (const std::size_t dash = summary.find(" — "); dash != std::string::npos) summary = summary.substr(dash + 5);
  std::ostringstream out;
  out << ".\\\" meridian(1), generated by `meridian man` from the command-line definition; do not edit.\n"
      << ".TH MERIDIAN 1 \"\" \"meridian " << version_string << "\" \"User Commands\"\n"
      << ".nh\n.ad l\n"  // no hyphenation, ragged right: option names and paths stay whole
      << ".SH NAME\n"
      << program << " \\- " << roff(summary) << "\n"
      << ".SH SYNOPSIS\n"
      << bold(program) << " " << italic("SUBCOMMAND") << " [" << italic("OPTIONS") << "] [" << italic("ARGUMENTS")
      << "]\n.br\n"
      << bold(program + " help") << " [" << italic("SUBCOMMAND") << "]\n.br\n"
      << bold(program + " --version") << "\n"
      << ".SH DESCRIPTION\n"
      << bold(program)
      << " finds true north (the astronomic azimuth) by multiple\\-position gyrocompassing: it simulates a "
         "scenario exactly, solves recorded gyro and IMU logs for an azimuth with its uncertainty, reduces it "
         "to the conventional pole, geodetic and grid azimuths, budgets and designs a campaign, and "
         "characterises a gyro by its Allan deviations. One subcommand per job; inside, every quantity is SI, "
         "and every file key and option carries its unit in its name.\n"
      << ".SH SUBCOMMANDS\n";
  for (const CommandDoc& sub : doc.commands) out << ".TP\n" << bold(sub.name) << "\n" << roff(sub.description) << "\n";
  out << ".TP\n" << bold("help") << "\n" << roff(kHelpDescription) << "\n";
  out << ".SH OPTIONS\n";
  for (const OptionDoc& o : doc.app.options) option_entry(out, o);
  for (const CommandDoc& sub : doc.commands) {
    out << ".SS " << bold(program + " " + sub.name) << "\n"
        << usage(sub, program) << "\n.PP\n"
        << roff(sub.description) << "\n";
    for (const OptionDoc& o : sub.options) option_entry(out, o);
  }
  out << ".SS " << bold(program + " help") << "\n"
      << bold(program + " help") << " [" << italic("SUBCOMMAND") << "]\n.PP\n"
      << roff(kHelpDescription) << " (the same as " << bold(program + " SUBCOMMAND --help") << ").\n";
  out << ".SH \"EXIT STATUS\"\n";
  for (const ExitStatus& s : kExitStatuses) out << ".TP\n.B " << s.code << "\n" << roff(s.meaning) << "\n";
  out << ".SH ENVIRONMENT\n"
         ".TP\n.B MERIDIAN_DATA_DIR\n"
         "the folder of the shipped data (the IERS Earth orientation extract, "
      << roff("`--eop builtin`") << "); without it, " << roff("share/meridian")
      << " beside the binary, then under the install prefix.\n"
         ".SH \"SEE ALSO\"\n"
      << bold("gnuplot") << "(1), which draws the " << roff("--plot") << " figures. "
      << "README.md and docs/ in the source distribution: the theory, every JSON key, the file formats.\n";
  return out.str();
}

std::string bash_script(const CliDoc& doc) {
  std::ostringstream out;
  const std::string commands = joined(doc.names, " ");
  out << "# bash completion for meridian, generated by `meridian completion bash` from the CLI definition.\n"
         "# Install: meridian completion bash > ~/.local/share/bash-completion/completions/meridian\n"
         "# (or: source <(meridian completion bash))\n"
         "_meridian() {\n"
         "  local cur=\"${COMP_WORDS[COMP_CWORD]}\" prev=\"${COMP_WORDS[COMP_CWORD-1]}\" sub=\"\" i opts=\"\" "
         "pos=\"\"\n"
         "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
         "    case \"${COMP_WORDS[i]}\" in -*) ;; *) sub=\"${COMP_WORDS[i]}\"; break ;; esac\n"
         "  done\n"
         "  local commands=\""
      << commands
      << "\"\n"
         "  if [[ -z \"$sub\" ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$commands help --help --version\" -- \"$cur\"))\n"
         "    return\n"
         "  fi\n"
         "  case \"$sub\" in\n"
         "    help)\n"
         "      [[ $COMP_CWORD -eq $((i + 1)) ]] && COMPREPLY=($(compgen -W \"$commands\" -- \"$cur\"))\n"
         "      return ;;\n";
  for (const CommandDoc& sub : doc.commands) {
    std::string opts, valued, positional;
    out << "    " << sub.name << ")\n      case \"$prev\" in\n";
    for (const OptionDoc& o : sub.options) {
      if (o.positional) {  // a positional that takes one of a set (completion's shell)
        positional += (positional.empty() ? "" : " ") + joined(o.choices, " ");
        continue;
      }
      opts += " " + joined(o.names, " ");
      if (o.max == 0) continue;  // a flag: no value
      if (!o.choices.empty())
        out << "        " << joined(o.names, "|") << ") COMPREPLY=($(compgen -W \"" << joined(o.choices, " ")
            << "\" -- \"$cur\")); return ;;\n";
      else
        valued += (valued.empty() ? "" : "|") + joined(o.names, "|");
    }
    if (!valued.empty()) out << "        " << valued << ") COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n";
    out << "      esac\n      opts=\"" << opts.substr(opts.empty() ? 0 : 1) << "\"";
    if (!positional.empty()) out << " pos=\"" << positional << "\"";
    out << " ;;\n";
  }
  out << "  esac\n"
         "  if [[ \"$cur\" == -* ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
         "  elif [[ -n \"$pos\" ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$pos\" -- \"$cur\"))\n"
         "  else\n"
         "    COMPREPLY=($(compgen -f -- \"$cur\"))\n"
         "  fi\n"
         "}\n"
         "complete -o filenames -o bashdefault -F _meridian meridian\n";
  return out.str();
}

// zsh: every spec is one single-quoted word (a ' is '\''); inside it _arguments reads [help] with
// \[ \] escaped and :message:action with \: escaped (zshcompsys(1), "_arguments"): `specials` get a
// backslash; a help text is one line.
std::string zsh_word(std::string_view s, std::string_view specials = "") {
  std::string q;
  for (char c : s) {
    if (specials.find(c) != std::string_view::npos) q += '\\';
    q += c == '\'' ? std::string("'\\''") : std::string(1, c == '\n' && !specials.empty() ? ' ' : c);
  }
  return q;
}
std::string zsh_help(std::string_view s) { return zsh_word(s, "[]\\"); }
std::string zsh_message(std::string_view s) { return zsh_word(s, ":\\"); }

// The action completing an option's value: its set, file names for text, nothing for numbers.
std::string zsh_action(const OptionDoc& o) {
  if (!o.choices.empty()) return "(" + joined(o.choices, " ") + ")";
  return o.value == "TEXT" ? "_files" : " ";
}

std::string zsh_option_specs(const OptionDoc& o) {
  std::string excluded = o.help ? "- *" : joined(o.names, " ");  // --help ends the command line
  for (const std::vector<std::string>& x : o.excludes) excluded += " " + joined(x, " ");
  const bool repeatable = o.max > 1 && o.min != o.max;  // a list: one value per occurrence here
  std::string value;
  for (int i = 0; i < (repeatable ? 1 : o.max); ++i)  // a fixed count (x 3) takes that many words
    value += ":" + zsh_message(o.value) + ":" + zsh_action(o);
  std::string specs;
  for (const std::string& n : o.names) {
    specs += "    '(" + excluded + ")" + (repeatable ? "*" : "") + n + (o.max > 0 ? "=" : "") + "[" +
             zsh_help(o.description) + "]" + value + "' \\\n";
  }
  return specs;
}

std::string zsh_function_name(const CommandDoc& sub) {
  std::string f = "_meridian_" + sub.name;
  for (char& c : f)
    if (c == '-') c = '_';
  return f;
}

std::string zsh_script(const CliDoc& doc) {
  std::ostringstream out;
  out << "#compdef meridian\n"
         "# zsh completion for meridian, generated by `meridian completion zsh` from the CLI definition.\n"
         "# Install: meridian completion zsh > ~/.zsh/completions/_meridian, with that folder in $fpath\n"
         "# before compinit (or, after compinit: source <(meridian completion zsh)).\n\n";
  for (const CommandDoc& sub : doc.commands) {
    out << zsh_function_name(sub) << "() {\n  _arguments -s -S \\\n";
    for (const OptionDoc& o : sub.options) {
      if (!o.positional) {
        out << zsh_option_specs(o);
        continue;
      }
      const std::string lead = o.max > 1 ? "*" : (o.required ? "" : ":");
      out << "    '" << lead << ":" << zsh_message(o.names.front()) << ":" << zsh_action(o) << "' \\\n";
    }
    out << "    && return 0\n  return 1\n}\n\n";
  }
  out << "_meridian() {\n"
         "  local curcontext=\"$curcontext\" state line ret=1\n"
         "  typeset -A opt_args\n"
         "  _arguments -C \\\n";
  for (const OptionDoc& o : doc.app.options)
    for (const std::string& n : o.names) out << "    '(- *)" << n << "[" << zsh_help(o.description) << "]' \\\n";
  out << "    '1: :->command' \\\n"
         "    '*:: :->argument' && ret=0\n"
         "  case $state in\n"
         "    command)\n"
         "      local -a commands\n"
         "      commands=(\n";
  for (const CommandDoc& sub : doc.commands)
    out << "        '" << sub.name << ":" << zsh_word(sub.description) << "'\n";
  out << "        'help:" << zsh_word(kHelpDescription) << "'\n"
      << "      )\n"
         "      _describe -t commands 'meridian subcommand' commands && ret=0 ;;\n"
         "    argument)\n"
         "      curcontext=\"${curcontext%:*:*}:meridian-$words[1]:\"\n"
         "      case $words[1] in\n";
  for (const CommandDoc& sub : doc.commands)
    out << "        " << sub.name << ") " << zsh_function_name(sub) << " && ret=0 ;;\n";
  out << "        help) _arguments '1:subcommand:(" << joined(doc.names, " ") << ")' && ret=0 ;;\n"
      << "      esac ;;\n"
         "  esac\n"
         "  return ret\n"
         "}\n\n"
         "# Autoloaded from $fpath, the file is the function's body; sourced, it registers it.\n"
         "if [[ \"${funcstack[1]}\" == _meridian ]]; then\n"
         "  _meridian \"$@\"\n"
         "else\n"
         "  compdef _meridian meridian\n"
         "fi\n";
  return out.str();
}

}  // namespace

Runner register_man(CLI::App& app, FieldFlags&) {
  app.add_subcommand("man", "Print the manual page meridian(1), generated from this CLI: meridian man | man -l -");
  return [&app]() {
    std::cout << man_page(cli_doc(app));
    return 0;
  };
}

Runner register_completion(CLI::App& app, FieldFlags&) {
  auto* cmd = app.add_subcommand(
      "completion",
      "Print a shell completion script generated from this CLI: source <(meridian completion bash), or zsh");
  auto shell = std::make_shared<std::string>();
  cmd->add_option("shell", *shell, "the shell: bash or zsh")->required()->check(CLI::IsMember({"bash", "zsh"}));
  return [&app, shell]() {
    std::cout << (*shell == "zsh" ? zsh_script(cli_doc(app))
                                  : bash_script(cli_doc(app)));  // IsMember above: bash or zsh
    return 0;
  };
}

}  // namespace meridian::cli
