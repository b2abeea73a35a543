#!/usr/bin/env bash
# Generates the man page (adaptune.1, adaptune.1.gz) and the bash completion (adaptune.bash) from
# the built program's `adaptune --help` and `adaptune <subcommand> --help`, so both follow the
# options CLI11 actually parses. Usage: gen_docs.sh ADAPTUNE OUT_DIR VERSION
set -euo pipefail
exe=$1 out=$2 version=$3
mkdir -p "$out"
top=$("$exe" --help)
# Subcommands: the lines under "Subcommands:", first word.
mapfile -t subs < <(printf '%s\n' "$top" | awk '/^Subcommands:/ {s = 1; next} s && /^  [a-z]/ {print $1}')
[ ${#subs[@]} -gt 0 ] || { echo "gen_docs: no subcommands in '$exe --help'" >&2; exit 1; }

# Escapes help text for groff inside .nf: backslashes, and lines starting with . or '.
roff() { sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/"; }

{
  echo ".TH ADAPTUNE 1 \"\" \"adaptune $version\" \"User Commands\""
  echo ".SH NAME"
  echo "adaptune \\- identify servo plants, design and analyse PD / adaptive controllers, emit controller configs"
  echo ".SH SYNOPSIS"
  echo ".B adaptune"
  echo "\\fISUBCOMMAND\\fR [\\fIOPTIONS\\fR] \\fIFILE\\fR..."
  echo ".br"
  echo ".B adaptune"
  echo "\\-\\-help | \\-\\-version"
  echo ".SH DESCRIPTION"
  echo "The text below is the program's own \\fB\\-\\-help\\fR and that of every subcommand."
  echo ".PP"
  echo ".nf"
  printf '%s\n' "$top" | roff
  echo ".fi"
  echo ".SH SUBCOMMANDS"
  for s in "${subs[@]}"; do
    echo ".SS $s"
    echo ".nf"
    "$exe" "$s" --help | roff
    echo ".fi"
  done
  cat <<'ROFF'
.SH EXIT STATUS
.TP
.B 0
success; also \-\-help and \-\-version
.TP
.B 1
solver or simulation failure (a diverged closed loop, no usable feasible design, a failed fit,
an optimiser module that cannot be loaded)
.TP
.B 2
bad input or usage; the message names the file, line, field, value and the rule
.TP
.B 3
a regression check failed (\-\-expect, \-\-expect\-objective)
.SH ENVIRONMENT
.TP
.B ADAPTUNE_SOLVERS_MODULE
the file of the optimiser module (NLopt and Ipopt backends) to load instead of the one next to
the program
.SH FILES
.TP
.I <prefix>/lib/adaptune/libadaptune_solvers.so
the optimiser module, loaded by \fBdesign\fR and \fBpipeline\fR on their first optimisation and
looked up relative to the program (\fI<program dir>/../lib/adaptune/\fR)
.SH SEE ALSO
The documentation in docs/ of the source tree: cli.md, config.md, identify.md, design.md,
poles.md, observer.md, pipeline.md.
ROFF
} > "$out/adaptune.1.tmp"
mv "$out/adaptune.1.tmp" "$out/adaptune.1"
gzip -9 -n -c "$out/adaptune.1" > "$out/adaptune.1.gz.tmp"
mv "$out/adaptune.1.gz.tmp" "$out/adaptune.1.gz"

# Bash completion: subcommands, then per subcommand its options; values of options with a fixed
# set ({a,b,c} in the help) complete from that set, everything else falls back to file names.
{
  echo "# bash completion for adaptune $version, generated from its --help by cmake/gen_docs.sh"
  echo "_adaptune() {"
  echo "  local cur=\${COMP_WORDS[COMP_CWORD]} prev=\${COMP_WORDS[COMP_CWORD-1]} sub= i"
  echo "  for ((i = 1; i < COMP_CWORD; i++)); do"
  echo "    case \${COMP_WORDS[i]} in $(IFS='|'; echo "${subs[*]}")) sub=\${COMP_WORDS[i]}; break ;; esac"
  echo "  done"
  echo "  local opts"
  echo "  case \$sub in"
  echo "    '') opts='${subs[*]} --help --version' ;;"
  for s in "${subs[@]}"; do
    help=$("$exe" "$s" --help)
    opts=$(printf '%s\n' "$help" | awk '/^  -/ {n = split($1, a, ","); for (i = 1; i <= n; i++) printf "%s ", a[i]}')
    echo "    $s) opts='${opts% }' ;;"
  done
  echo "  esac"
  # Options with choices: "--format TEXT:{ros2_control,header,yaml}".
  echo "  case \$sub:\$prev in"
  for s in "${subs[@]}"; do
    "$exe" "$s" --help | awk -v s="$s" '/^  -[^ ]* [^ ]*\{[^}]*\}/ {
        match($0, /\{[^}]*\}/); c = substr($0, RSTART + 1, RLENGTH - 2); gsub(",", " ", c)
        n = split($1, a, ","); for (i = 1; i <= n; i++)
          printf "    %s:%s) COMPREPLY=($(compgen -W \"%s\" -- \"$cur\")); return ;;\n", s, a[i], c }'
  done
  echo "  esac"
  echo "  if [[ \$cur == -* || -z \$sub ]]; then"
  echo "    COMPREPLY=(\$(compgen -W \"\$opts\" -- \"\$cur\"))"
  echo "  else"
  echo "    COMPREPLY=()"
  echo "  fi"
  echo "}"
  echo "complete -o default -o bashdefault -F _adaptune adaptune"
} > "$out/adaptune.bash.tmp"
bash -n "$out/adaptune.bash.tmp"
mv "$out/adaptune.bash.tmp" "$out/adaptune.bash"
