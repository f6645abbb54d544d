// Settings of the extension and how they reach the server. No `vscode` import:
// unit-tested under plain node (test/settings.test.ts).

/** The user-facing settings (`mimic.*` in settings.json). */
export interface MimicSettings {
  profile: string;
  rate: number;
  inlayHintsEnable: boolean;
  serverPath: string;
  traceServer: "off" | "messages" | "verbose";
}

/** What the server receives, as initializationOptions and in
 *  workspace/didChangeConfiguration `settings`: the section `mimic`. */
export interface ServerSettings {
  mimic: {
    profile: string;
    rate: number;
    inlayHints: { enable: boolean };
  };
}

export const DEFAULTS: MimicSettings = {
  profile: "",
  rate: 60,
  inlayHintsEnable: true,
  serverPath: "mimic-ls",
  traceServer: "off",
};

/** A getter like `WorkspaceConfiguration.get` on the `mimic` section. */
export type Getter = (key: string) => unknown;

/** Reads and sanitizes the settings: a wrong type falls back to the default. */
export function readSettings(get: Getter): MimicSettings {
  const str = (key: string, dflt: string) => {
    const v = get(key);
    return typeof v === "string" ? v : dflt;
  };
  const rate = get("rate");
  const inlay = get("inlayHints.enable");
  const trace = get("trace.server");
  const serverPath = str("server.path", DEFAULTS.serverPath).trim();
  return {
    profile: str("profile", DEFAULTS.profile).trim(),
    rate: typeof rate === "number" && Number.isFinite(rate) && rate > 0 ? rate : DEFAULTS.rate,
    inlayHintsEnable: typeof inlay === "boolean" ? inlay : DEFAULTS.inlayHintsEnable,
    serverPath: serverPath === "" ? DEFAULTS.serverPath : serverPath,
    traceServer: trace === "messages" || trace === "verbose" ? trace : "off",
  };
}

export function toServerSettings(s: MimicSettings): ServerSettings {
  return {
    mimic: {
      profile: s.profile,
      rate: s.rate,
      inlayHints: { enable: s.inlayHintsEnable },
    },
  };
}

/** Answers a server's workspace/configuration request: `mimic` gets the
 *  section, `mimic.rate` etc. the value, anything else null. */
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
