#!/usr/bin/env bash
# Installs MIMIC support into Helix: merges languages.toml (with the grammar
# path of this checkout), copies the queries into the runtime and builds the
# grammar. Usage: editors/helix/install.sh [HELIX_CONFIG_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
config="${1:-${XDG_CONFIG_HOME:-$HOME/.config}/helix}"
mkdir -p "$config/runtime/queries/mimic"
cp "$here"/queries/mimic/*.scm "$config/runtime/queries/mimic/"
langs="$config/languages.toml"
if [ -f "$langs" ] && grep -q 'name = "mimic"' "$langs"; then
  echo "$langs already has a mimic language; left unchanged"
else
  { echo; sed "s|/path/to/mimic/syntax/tree-sitter-mimic|$repo/syntax/tree-sitter-mimic|" "$here/languages.toml"; } >>"$langs"
  echo "appended the mimic language to $langs"
fi
if command -v hx >/dev/null; then
  hx --grammar build
else
  echo "hx not found: run 'hx --grammar build' once Helix is installed"
fi
