// Copies the TextMate grammars from the repository's syntax/ folder into the
// extension (syntaxes/), because `vsce package` only packs this folder.
// syntax/ stays the single source of truth; syntaxes/ is git-ignored.
import { copyFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const from = join(here, "..", "..", "..", "syntax");
const to = join(here, "..", "syntaxes");
mkdirSync(to, { recursive: true });
for (const name of ["mimic.tmLanguage.json", "mimic-xpr.tmLanguage.json"]) {
  copyFileSync(join(from, name), join(to, name));
  console.log(`copied syntax/${name} -> editors/vscode/syntaxes/${name}`);
}
