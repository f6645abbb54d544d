// Settings of the extension and how they reach the server. No `vscode` import:
// unit-tested under plain node (test/settings.test.ts).
//
// Only what the user set is sent: an override the server receives wins over
// the project's mimic.toml, so a setting left unset must not reach it (the
// project's rate, tolerance and sample limit then apply, as in `mimic
// compile`).

/** The user-facing settings (`mimic.*` in settings.json). */
export interface MimicSettings {
  /** A built-in profile name or a path to a profile file; "" for none. */
  profile: string;
  /** Frames per second; undefined: the project's, else 60. */
  rate: number | undefined;
  /** Thinning tolerance; undefined: the project's, else 1e-6. */
  tolerance: number | undefined;
  /** The sample limit; undefined: the server's default. */
  maxSamples: number | undefined;
  /** Constants for `value=NAME`, over the project's `[constants]`. */
  defines: Record<string, number>;
  /** The project root, relative to the workspace folder; "": not set. */
  root: string;
  /** Folders that may be read besides the project root. */
  allowRead: string[];
  /** The largest file read, in bytes; undefined: the server's 16 MiB. */
  maxFileBytes: number | undefined;
  /** Base URL of the diagnostic codes' documentation; "": no links. */
  docsUrl: string;
  inlayHintsEnable: boolean;
  /** The server binary; "": the one bundled with the extension. */
  serverPath: string;
  traceServer: "off" | "messages" | "verbose";
}

/** What the server receives, as initializationOptions and in
 *  workspace/didChangeConfiguration `settings`: the section `mimic`, with
 *  only the keys the user set (and `inlayHints`, the client's own). */
export interface ServerSettings {
  mimic: {
    profile?: string;
    rate?: number;
    tolerance?: number;
    maxSamples?: number;
    defines?: Record<string, number>;
    root?: string;
    allowRead?: string[];
    maxFileBytes?: number;
    docsUrl?: string;
    inlayHints: { enable: boolean };
  };
}

export const DEFAULTS: MimicSettings = {
  profile: "",
  rate: undefined,
  tolerance: undefined,
  maxSamples: undefined,
  defines: {},
  root: "",
  allowRead: [],
  maxFileBytes: undefined,
  docsUrl: "",
  inlayHintsEnable: true,
  serverPath: "",
  traceServer: "off",
};

/** A getter like `WorkspaceConfiguration.get` on the `mimic` section. */
export type Getter = (key: string) => unknown;

const finite = (v: unknown): v is number => typeof v === "number" && Number.isFinite(v);

/** Reads and sanitizes the settings: a wrong type, or a value out of range,
 *  counts as not set (null is VS Code's "not set" for these settings). */
export function readSettings(get: Getter): MimicSettings {
  const str = (key: string) => {
    const v = get(key);
    return typeof v === "string" ? v.trim() : "";
  };
  const rate = get("rate");
  const tolerance = get("tolerance");
  const maxSamples = get("maxSamples");
  const maxFileBytes = get("maxFileBytes");
  const inlay = get("inlayHints.enable");
  const trace = get("trace.server");
  return {
    profile: str("profile"),
    rate: finite(rate) && rate > 0 ? rate : undefined,
    tolerance: finite(tolerance) && tolerance >= 0 ? tolerance : undefined,
    maxSamples: finite(maxSamples) && Number.isInteger(maxSamples) && maxSamples >= 0 ? maxSamples : undefined,
    defines: readDefines(get("defines")),
    root: str("root"),
    allowRead: readFolders(get("allowRead")),
    maxFileBytes: finite(maxFileBytes) && Number.isInteger(maxFileBytes) && maxFileBytes >= 1 ? maxFileBytes : undefined,
    docsUrl: str("docsUrl"),
    inlayHintsEnable: typeof inlay === "boolean" ? inlay : DEFAULTS.inlayHintsEnable,
    serverPath: str("server.path"),
    traceServer: trace === "messages" || trace === "verbose" ? trace : "off",
  };
}

/** `mimic.defines`: the entries whose value is a finite number. */
function readDefines(v: unknown): Record<string, number> {
  const out: Record<string, number> = {};
  if (v === null || typeof v !== "object" || Array.isArray(v)) return out;
  for (const [name, value] of Object.entries(v as Record<string, unknown>)) {
    if (finite(value)) out[name] = value;
  }
  return out;
}

/** `mimic.allowRead`: the strings of the list, trimmed, blank ones left out. */
function readFolders(v: unknown): string[] {
  if (!Array.isArray(v)) return [];
  return v.filter((f): f is string => typeof f === "string").map((f) => f.trim()).filter((f) => f !== "");
}

export function toServerSettings(s: MimicSettings): ServerSettings {
  const mimic: ServerSettings["mimic"] = { inlayHints: { enable: s.inlayHintsEnable } };
  if (s.profile !== "") mimic.profile = s.profile;
  if (s.rate !== undefined) mimic.rate = s.rate;
  if (s.tolerance !== undefined) mimic.tolerance = s.tolerance;
  if (s.maxSamples !== undefined) mimic.maxSamples = s.maxSamples;
  if (Object.keys(s.defines).length > 0) mimic.defines = { ...s.defines };
  if (s.root !== "") mimic.root = s.root;
  if (s.allowRead.length > 0) mimic.allowRead = [...s.allowRead];
  if (s.maxFileBytes !== undefined) mimic.maxFileBytes = s.maxFileBytes;
  if (s.docsUrl !== "") mimic.docsUrl = s.docsUrl;
  return { mimic };
}

/** Answers a server's workspace/configuration request: `mimic` gets the
 *  section, `mimic.rate` etc. the value (null when not set), anything else
 *  null. */
export function answerConfiguration(items: { section?: string }[], s: MimicSettings): unknown[] {
  const root = toServerSettings(s) as unknown as Record<string, unknown>;
  return items.map(({ section }) => {
    if (!section) return root;
    let node: unknown = root;
    for (const part of section.split(".")) {
      if (node === null || typeof node !== "object" || !(part in (node as object))) return null;
      node = (node as Record<string, unknown>)[part];
    }
    return node;
  });
}

/** Whether a configuration change needs a server restart (rather than a
 *  didChangeConfiguration notification). */
export function needsRestart(before: MimicSettings, after: MimicSettings): boolean {
  return before.serverPath !== after.serverPath;
}
