#!/usr/bin/env bash
# Compiles a compare.tex on its own: a minimal article (booktabs, graphicx) around
# it, run through pdflatex in a scratch folder; writes PDF (default: beside the .tex, .pdf) and,
# on a LaTeX error, exits 1 with pdflatex's log.
#   scripts/tex_standalone.sh TEX [PDF]
set -euo pipefail
if [ $# -lt 1 ] || [ $# -gt 2 ] || [ ! -f "$1" ]; then
  echo "usage: tex_standalone.sh TEX [PDF] (TEX an existing file)" >&2
  exit 2
fi
tex=$(realpath "$1")
pdf=${2:-${tex%.tex}.pdf}
command -v pdflatex >/dev/null || {
  echo "tex_standalone.sh: no pdflatex (Debian: apt-get install texlive-latex-recommended)" >&2
  exit 2
}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cat >"$scratch/table.tex" <<TEX
\documentclass{article}
\usepackage[margin=1.5cm,landscape]{geometry}
\usepackage{booktabs}
\usepackage{graphicx}
\pagestyle{empty}
\begin{document}
\input{$tex}
\end{document}
TEX
if ! (cd "$scratch" && pdflatex -interaction=nonstopmode -halt-on-error table.tex >/dev/null); then
  cat "$scratch/table.log" >&2
  echo "tex_standalone.sh: pdflatex failed on $1" >&2
  exit 1
fi
mv "$scratch/table.pdf" "$pdf"
echo "$pdf"
