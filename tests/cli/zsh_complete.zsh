# What zsh completes for command lines, with the completion function in FOLDER/_meridian: one
# interactive zsh in a pseudo-terminal (zsh/zpty), compinit, then for each line: the words typed, a
# widget that runs complete-word, and the line cleared (the terminal's output is read and dropped). Every candidate compadd is given is written
# to OUT as "CAND:word", and each line's end as "END"; exit 1 if a line did not finish in 20 s.
#   usage: zsh -f zsh_complete.zsh FOLDER MERIDIAN_DIR OUT 'meridian solve x.csv --meth' ...
zmodload zsh/zpty || exit 77
folder=$1 bindir=$2 out=$3
shift 3
: >"$out"
zpty z zsh -f -i
zpty -w z "PS1='> '; fpath=(${(q)folder} \$fpath); path=(${(q)bindir} \$path); autoload -U compinit; compinit -u -D"
zpty -w z "compadd() { local -a a; builtin compadd -O a \"\$@\"; local c; for c in \$a; do print -r -- \"CAND:\$c\" >>${(q)out}; done; builtin compadd \"\$@\" }"
zpty -w z "comptest() { zle complete-word; print END >>${(q)out} }; zle -N comptest; bindkey '^T' comptest"
n=0 rc=0
for typed in "$@"; do
  n=$((n + 1))
  zpty -w -n z "$typed"$'\x14'
  for i in {1..400}; do
    while zpty -rt z chunk; do :; done  # drain the terminal, or zsh blocks once it is full
    (( $(grep -c '^END$' "$out") >= n )) && break
    sleep 0.05
  done
  (( $(grep -c '^END$' "$out") >= n )) || { rc=1; break; }
  zpty -w -n z $'\x15'  # kill-whole-line: the next line starts empty
done
zpty -d z
exit $rc
