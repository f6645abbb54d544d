// VS Code entry point: starts mimic-ls, keeps its settings in sync, and adds
// the commands MIMIC: Compile to JSON / CSV, MIMIC: Show curves, MIMIC:
// Open Preview (preview.ts), MIMIC: Show timeline (timeline.ts). The logic
// that needs no VS Code lives in settings.ts, serverPath.ts, compile.ts,
// plot.ts, preview.ts and timeline.ts (unit-tested under node).
import * as fs from "node:fs";
import * as os from "node:os";
import * as vscode from "vscode";
import {
  DidChangeConfigurationNotification,
  ExecuteCommandRequest,
  LanguageClient,
  LanguageClientOptions,
  ServerOptions,
  State,
} from "vscode-languageclient/node";
import { compileArguments, Format, interpretCompileResult, interpretPlotResult, outputFromCommandArg, plotArguments } from "./compile";
import { debounce, errorHtml, plotHtml, REFRESH_DEBOUNCE_MS } from "./plot";
import { PREVIEW_COMMAND, PreviewClient, Previews } from "./preview";
import { INSTALL_COMMAND, resolveServerPath } from "./serverPath";
import { showTimeline } from "./timeline";
import { answerConfiguration, MimicSettings, needsRestart, readSettings, toServerSettings } from "./settings";

let client: LanguageClient | undefined;
let output: vscode.OutputChannel;
let settings: MimicSettings;

function currentSettings(): MimicSettings {
  const cfg = vscode.workspace.getConfiguration("mimic");
  return readSettings((key) => cfg.get(key));
}

function isExecutable(p: string): boolean {
  try {
    fs.accessSync(p, fs.constants.X_OK);
    return fs.statSync(p).isFile();
  } catch {
    return false;
  }
}

async function startClient(context: vscode.ExtensionContext): Promise<void> {
  const resolved = resolveServerPath(settings.serverPath, {
    platform: process.platform,
    env: process.env,
    home: os.homedir(),
    workspaceFolders: (vscode.workspace.workspaceFolders ?? []).map((f) => f.uri.fsPath),
    extensionPath: context.extensionPath,
    isExecutable,
  });
  if (!resolved.ok) {
    output.appendLine(resolved.message);
    const copy = "Copy install command";
    const open = "Open settings";
    const choice = await vscode.window.showErrorMessage(resolved.message, copy, open);
    if (choice === copy) await vscode.env.clipboard.writeText(INSTALL_COMMAND);
    if (choice === open) await vscode.commands.executeCommand("workbench.action.openSettings", "mimic.server.path");
    return;
  }

  const serverOptions: ServerOptions = { command: resolved.path, args: ["--stdio"] };
  const clientOptions: LanguageClientOptions = {
    documentSelector: [
      { scheme: "file", language: "mimic" },
      { scheme: "untitled", language: "mimic" },
      { scheme: "file", language: "mimic-xpr" },
    ],
    initializationOptions: toServerSettings(settings),
    outputChannel: output,
    middleware: {
      workspace: {
        // Answer workspace/configuration with the same shape as
        // initializationOptions, not VS Code's raw `mimic` section.
        configuration: (params) => answerConfiguration(params.items, currentSettings()),
      },
      // The code lens on `main` runs `mimic.preview` on its document: open
      // the preview beside the editor rather than drop the server's URL.
      executeCommand: async (command, args, next) => {
        const uri = command === PREVIEW_COMMAND ? lensDocumentUri(args) : undefined;
        const doc = uri && vscode.workspace.textDocuments.find((d) => d.uri.toString() === uri);
        if (!doc || !previews) return next(command, args);
        try {
          await previews.open(doc);
        } catch (e) {
          vscode.window.showErrorMessage(`MIMIC: the preview failed: ${e instanceof Error ? e.message : e}`);
        }
        return undefined;
      },
    },
  };
  // The id "mimic" makes the client honour `mimic.trace.server`.
  client = new LanguageClient("mimic", "MIMIC language server", serverOptions, clientOptions);
  try {
    await client.start();
    output.appendLine(`started ${resolved.path} --stdio (${resolved.source === "setting" ? "mimic.server.path" : resolved.source === "bundled" ? "bundled with the extension" : "found on PATH"})`);
  } catch (e) {
    vscode.window.showErrorMessage(`MIMIC: could not start ${resolved.path}: ${e instanceof Error ? e.message : e}`);
  }
  context.subscriptions.push({ dispose: () => void client?.stop() });
}

async function restartClient(context: vscode.ExtensionContext): Promise<void> {
  const old = client;
  client = undefined;
  if (old) await old.stop().catch(() => undefined);
  await startClient(context);
}

function runningClient(): LanguageClient | undefined {
  if (client && client.state === State.Running) return client;
  vscode.window.showErrorMessage(`MIMIC: the language server is not running. Install it with \`${INSTALL_COMMAND}\`.`);
  return undefined;
}

/** The document of a `mimic.preview` lens command (`[{ "uri": ... }]`). */
function lensDocumentUri(args: unknown[]): string | undefined {
  const first = args[0] as { uri?: unknown } | string | undefined;
  if (typeof first === "string") return first;
  return typeof first?.uri === "string" ? first.uri : undefined;
}

function mimicEditorDocument(): vscode.TextDocument | undefined {
  const doc = vscode.window.activeTextEditor?.document;
  if (doc?.languageId === "mimic") return doc;
  vscode.window.showErrorMessage("MIMIC: open a .mimic file first.");
  return undefined;
}

/** MIMIC: Compile to JSON/CSV. Without an argument the tracks open in a new
 *  untitled editor; with `{ "output": path }` (from a keybinding or another
 *  extension) the server writes them there. */
async function compile(format: Format, arg: unknown): Promise<void> {
  const doc = mimicEditorDocument();
  const c = doc && runningClient();
  if (!doc || !c) return;
  let out = outputFromCommandArg(arg);
  if (format === "gltf" && out === undefined) {
    // A glTF goes to a file (.glb is binary); ask where.
    const target = await vscode.window.showSaveDialog({
      defaultUri: vscode.Uri.file(doc.uri.fsPath.replace(/\.mimic$/, "") + ".glb"),
      filters: { glTF: ["glb", "gltf"] },
    });
    if (!target) return;
    out = target.fsPath;
  }
  try {
    const result = await c.sendRequest(ExecuteCommandRequest.type, {
      command: "mimic.compile",
      arguments: compileArguments(doc.uri.toString(), format, out),
    });
    const outcome = interpretCompileResult(result, format);
    if (outcome.kind === "written") {
      vscode.window.showInformationMessage(`MIMIC: tracks written to ${outcome.path}`);
    } else {
      const shown = await vscode.workspace.openTextDocument({ content: outcome.text, language: outcome.language });
      await vscode.window.showTextDocument(shown, { viewColumn: vscode.ViewColumn.Beside, preview: false });
    }
  } catch (e) {
    vscode.window.showErrorMessage(`MIMIC: compile failed: ${e instanceof Error ? e.message : e}`);
  }
}

/** MIMIC: Show timeline: the resolved times as text in a new editor. */
async function timeline(): Promise<void> {
  const doc = mimicEditorDocument();
  const c = doc && runningClient();
  if (!doc || !c) return;
  await showTimeline(vscode, doc.uri.toString(), {
    executeCommand: (command, args) => c.sendRequest(ExecuteCommandRequest.type, { command, arguments: args }),
  });
}

/** MIMIC: Show curves: a webview beside the editor, refreshed (debounced)
 *  while the document changes. One panel per document. */
const panels = new Map<string, vscode.WebviewPanel>();

async function showCurves(): Promise<void> {
  const doc = mimicEditorDocument();
  if (!doc || !runningClient()) return;
  const key = doc.uri.toString();
  const existing = panels.get(key);
  if (existing) {
    existing.reveal(vscode.ViewColumn.Beside, true);
    return;
  }
  const name = doc.uri.path.split("/").pop() ?? "curves";
  const panel = vscode.window.createWebviewPanel("mimic.curves", `Curves: ${name}`, {
    viewColumn: vscode.ViewColumn.Beside,
    preserveFocus: true,
  }, { enableScripts: false });
  panels.set(key, panel);

  const refresh = async () => {
    const c = client;
    if (!c || c.state !== State.Running) return;
    try {
      const result = await c.sendRequest(ExecuteCommandRequest.type, { command: "mimic.plot", arguments: plotArguments(key) });
      panel.webview.html = plotHtml(interpretPlotResult(result), `Curves: ${name}`, panel.webview.cspSource);
    } catch (e) {
      panel.webview.html = errorHtml(`mimic.plot failed: ${e instanceof Error ? e.message : e}`, panel.webview.cspSource);
    }
  };
  const later = debounce(() => void refresh(), REFRESH_DEBOUNCE_MS);
  const sub = vscode.workspace.onDidChangeTextDocument((e) => {
    if (e.document.uri.toString() === key) later();
  });
  panel.onDidDispose(() => {
    later.cancel();
    sub.dispose();
    panels.delete(key);
  });
  await refresh();
}

/** The running client as the preview uses it. */
function previewClient(): PreviewClient | undefined {
  const c = client;
  if (!c || c.state !== State.Running) return undefined;
  return {
    executeCommand: (command, args) => c.sendRequest(ExecuteCommandRequest.type, { command, arguments: args }),
    notify: (method, params) => void c.sendNotification(method, params),
  };
}

let previews: Previews | undefined;

/** MIMIC: Open Preview: the live preview beside the editor. */
async function openPreview(): Promise<void> {
  const doc = mimicEditorDocument();
  if (!doc || !runningClient() || !previews) return;
  try {
    await previews.open(doc);
  } catch (e) {
    vscode.window.showErrorMessage(`MIMIC: the preview failed: ${e instanceof Error ? e.message : e}`);
  }
}

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  output = vscode.window.createOutputChannel("MIMIC");
  settings = currentSettings();
  previews = new Previews(vscode, previewClient);
  context.subscriptions.push(
    previews,
    vscode.commands.registerCommand("mimic.openPreview", () => openPreview()),
    output,
    vscode.commands.registerCommand("mimic.compileJson", (arg?: unknown) => compile("json", arg)),
    vscode.commands.registerCommand("mimic.compileCsv", (arg?: unknown) => compile("csv", arg)),
    vscode.commands.registerCommand("mimic.compileLiveLink", (arg?: unknown) => compile("livelink", arg)),
    vscode.commands.registerCommand("mimic.compileGltf", (arg?: unknown) => compile("gltf", arg)),
    vscode.commands.registerCommand("mimic.showCurves", () => showCurves()),
    vscode.commands.registerCommand("mimic.showTimeline", () => timeline()),
    vscode.commands.registerCommand("mimic.restartServer", () => restartClient(context)),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (!e.affectsConfiguration("mimic")) return;
      const before = settings;
      settings = currentSettings();
      if (needsRestart(before, settings)) {
        await restartClient(context);
      } else if (client?.state === State.Running) {
        await client.sendNotification(DidChangeConfigurationNotification.type, { settings: toServerSettings(settings) });
      }
    }),
  );
  await startClient(context);
}

export async function deactivate(): Promise<void> {
  for (const panel of panels.values()) panel.dispose();
  previews?.dispose();
  await client?.stop();
}
