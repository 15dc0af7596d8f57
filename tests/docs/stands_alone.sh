#!/usr/bin/env bash
# The repository stands alone: no tracked file refers to a file outside it, every reference to
# the design page names it as docs/design.md, and every page or example that README.md and the
# docs name exists. Usage: stands_alone.sh [SOURCE_DIR]  (the test docs.repository_stands_alone)
set -uo pipefail
cd "${1:-$(dirname "$0")/../..}" || exit 2
self=tests/docs/stands_alone.sh
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard | grep -vxF "$self")
else  # a source tree without git: every file but the build folders
  mapfile -t files < <(find . -path ./build -prune -o -path ./.git -prune -o -type f -print |
                       sed 's|^\./||' | grep -vxF "$self")
fi
existing=()
for f in "${files[@]}"; do [ -f "$f" ] && existing+=("$f"); done
files=("${existing[@]}")
status=0
fail() { echo "FAIL $1"; status=1; }

# 1. Paths into the folder that once held the design note, the style guide and the paper.
while IFS= read -r hit; do fail "a path outside the repository: $hit"; done < <(
  grep -nIE '\.\./shared|shared/(design|style|paper)' -- "${files[@]}")

# 2. The design page is docs/design.md; its name without docs/ in front means the note that was
#    kept outside the repository (a Markdown link between two pages of docs/ is the exception).
while IFS= read -r hit; do
  file=${hit%%:*}
  case "$file" in docs/*.md) grep -qP '\]\(design\.md' <<<"${hit#*:*:}" && continue ;; esac
  fail "the design page without docs/ in front: $hit"
done < <(grep -nIP '(?<!docs/)\bdesign\.md' -- "${files[@]}")

# 3. Bare page names (style.md, say) must be pages of this repository: at the top, in docs/ or
#    beside the file that names them.
while IFS=: read -r file line name; do
  [ -f "$name" ] || [ -f "docs/$name" ] || [ -f "$(dirname "$file")/$name" ] ||
    fail "$file:$line names $name, which is not in the repository"
done < <(grep -noIP '(?<![\w/.$-])[A-Za-z][\w-]*\.md\b' -- "${files[@]}")

# 4. Every examples/*.yaml and docs/*.md (and examples/ecu/*) named anywhere exists, and so
#    does the target of every relative Markdown link in README.md and docs/*.md.
while IFS=: read -r file line name; do
  [ -e "$name" ] || fail "$file:$line names $name, which does not exist"
done < <(grep -noIP '(?<![\w/.$-])(docs|examples)/[\w./-]*\w\.(md|yaml|sh|py|png|h|c)\b' -- "${files[@]}")
for page in README.md docs/*.md; do
  while IFS=: read -r line link; do
    target=${link#](}; target=${target%)}; target=${target%%#*}
    [ -z "$target" ] && continue
    [ -e "$(dirname "$page")/$target" ] || fail "$page:$line links to $target, which does not exist"
  done < <(grep -noP '\]\((?![a-z]+:)[^)\s]+\)' "$page")
done

[ $status -eq 0 ] && echo "ok   the repository stands alone (${#files[@]} files)"
exit $status
