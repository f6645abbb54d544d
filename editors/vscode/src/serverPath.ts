// Finding the mimic-ls binary. No `vscode` import: unit-tested under node.
import * as path from "node:path";

export const INSTALL_COMMAND = "cargo install --path crates/mimic-ls";

export type Resolution = { ok: true; path: string } | { ok: false; message: string };

export interface Environment {
  platform: NodeJS.Platform;
  env: Record<string, string | undefined>;
  home: string;
  /** Workspace folders, for a relative `mimic.server.path`. */
  workspaceFolders: string[];
  /** Whether an executable file exists at this absolute path. */
  isExecutable(p: string): boolean;
}

/**
 * Resolves `mimic.server.path`:
 * - `~/...` is under the home directory;
 * - a path with a separator is used as is (absolute) or tried under each
 *   workspace folder (relative);
 * - a bare name is looked up on PATH (with PATHEXT on Windows).
 */
export function resolveServerPath(configured: string, e: Environment): Resolution {
  const name = configured.trim() || "mimic-ls";
  const p = e.platform === "win32" ? path.win32 : path.posix;
  const exts = e.platform === "win32" ? ["", ...(e.env.PATHEXT ?? ".EXE;.CMD;.BAT").split(";").filter(Boolean)] : [""];
  const tryFile = (file: string): string | undefined => {
    for (const ext of exts) {
      if (e.isExecutable(file + ext)) return file + ext;
    }
    return undefined;
  };

  let candidates: string[];
  const expanded = name === "~" || name.startsWith("~/") ? p.join(e.home, name.slice(1)) : name;
  if (p.isAbsolute(expanded)) {
    candidates = [expanded];
  } else if (expanded.includes("/") || (e.platform === "win32" && expanded.includes("\\"))) {
    candidates = e.workspaceFolders.map((w) => p.resolve(w, expanded));
  } else {
    const dirs = (e.env.PATH ?? e.env.Path ?? "").split(e.platform === "win32" ? ";" : ":").filter(Boolean);
    // cargo install puts binaries here; VS Code started from a desktop
    // launcher often lacks it on PATH.
    dirs.push(p.join(e.home, ".cargo", "bin"));
    candidates = dirs.map((d) => p.join(d, expanded));
  }
  for (const c of candidates) {
    const found = tryFile(c);
    if (found) return { ok: true, path: found };
  }
  const where = candidates.length ? ` (looked at: ${candidates.slice(0, 6).join(", ")}${candidates.length > 6 ? ", ..." : ""})` : "";
  return {
    ok: false,
    message:
      `MIMIC language server "${name}" not found${where}. ` +
      `Install it from the MIMIC repository with \`${INSTALL_COMMAND}\`, ` +
      `or set "mimic.server.path" to the mimic-ls binary.`,
  };
}
