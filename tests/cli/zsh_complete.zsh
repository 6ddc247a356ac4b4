# What zsh completes for a command line, with the completion function in FOLDER/_meridian: an
# interactive zsh in a pseudo-terminal (zsh/zpty), compinit, the words typed, then a widget that
# runs complete-word; every candidate compadd is given is written to OUT, one a line, then "END".
#   usage: zsh -f zsh_complete.zsh FOLDER MERIDIAN_DIR OUT 'meridian solve x.csv --meth'
zmodload zsh/zpty || exit 77
folder=$1 bindir=$2 out=$3 typed=$4
: >"$out"
zpty z zsh -f -i
zpty -w z "PS1='> '; fpath=(${(q)folder} \$fpath); path=(${(q)bindir} \$path); autoload -U compinit; compinit -u -D"
zpty -w z "compadd() { local -a a; builtin compadd -O a \"\$@\"; local c; for c in \$a; do print -r -- \"CAND:\$c\" >>${(q)out}; done; builtin compadd \"\$@\" }"
zpty -w z "comptest() { zle complete-word; print END >>${(q)out} }; zle -N comptest; bindkey '^T' comptest"
zpty -w z "$typed"$'\x14'
for i in {1..100}; do
  grep -q '^END$' "$out" && break
  sleep 0.05
done
zpty -d z
grep -q '^END$' "$out"
