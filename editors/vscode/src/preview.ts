// MIMIC: Open Preview — the live preview page of mimic-ls in a webview
// beside the editor, and the editor's cursor sent to it.
//
// The server's `mimic.preview` command starts a local page and answers its
// URL; the webview frames that page (through `asExternalUri`, so that it
// also works when the server runs on a remote host with a forwarded port).
// Cursor moves in the previewed document go to the server as the
// `mimic/previewCursor` notification; clicks on bars come back as
// `window/showDocument`, which the language client handles itself.
//
// This module takes the `vscode` API as an argument (it imports only its
// types), so it is unit-tested under node with a stand-in.
import type * as vscode from "vscode";
import { debounce, escapeHtml, webviewPage } from "./plot";

/** The server's command and notification. */
export const PREVIEW_COMMAND = "mimic.preview";
export const CURSOR_NOTIFICATION = "mimic/previewCursor";
/** How long the cursor must rest before it is sent. */
export const CURSOR_DEBOUNCE_MS = 40;

/** The arguments of `mimic.preview`: the document, and no showMessage (the
 *  webview shows the page). */
export function previewArguments(uri: string): unknown[] {
  return [{ uri, quiet: true }];
}

/** The page's URL from the command's result. */
export function interpretPreviewResult(result: unknown): string {
  const url = (result as { url?: unknown } | null)?.url;
  if (typeof url !== "string" || !/^http:\/\/(127\.0\.0\.1|localhost|\[::1\]):\d+\//.test(url)) {
    throw new Error(`unexpected result: ${JSON.stringify(result)}`);
  }
  return url;
}

/** `scheme://host:port` of a URL. */
export function originOf(url: string): string {
  const u = new URL(url);
  return `${u.protocol}//${u.host}`;
}

/** The webview's HTML: the page in a frame filling the panel; the CSP
 *  allows nothing but that frame. */
export function previewHtml(url: string, title: string): string {
  const origin = originOf(url);
  return webviewPage({
    title,
    csp: `default-src 'none'; frame-src ${origin}; style-src 'unsafe-inline';`,
    style: "html, body, iframe { margin: 0; padding: 0; border: 0; width: 100%; height: 100%; overflow: hidden; background: #0f1218; }",
    body: `<iframe src="${escapeHtml(url)}" title="${escapeHtml(title)}"></iframe>`,
  });
}

/** The notification's parameters (LSP positions; VS Code's are UTF-16). */
export function cursorParams(uri: string, line: number, character: number): unknown {
  return { textDocument: { uri }, position: { line, character } };
}

/** What the preview needs of the language client. */
export interface PreviewClient {
  executeCommand(command: string, args: unknown[]): Promise<unknown>;
  notify(method: string, params: unknown): void;
}

/** What the preview needs of `vscode`. */
export type PreviewApi = Pick<typeof vscode, "window" | "env" | "Uri" | "ViewColumn">;

/** One preview panel per document. */
export class Previews {
  private readonly panels = new Map<string, vscode.WebviewPanel>();
  private readonly subscriptions: vscode.Disposable[] = [];
  private readonly sendCursor = debounce((client: PreviewClient, uri: string, line: number, character: number) => {
    client.notify(CURSOR_NOTIFICATION, cursorParams(uri, line, character));
  }, CURSOR_DEBOUNCE_MS);

  constructor(private readonly api: PreviewApi, private readonly client: () => PreviewClient | undefined) {
    this.subscriptions.push(
      api.window.onDidChangeTextEditorSelection((e) => {
        const uri = e.textEditor.document.uri.toString();
        const c = this.client();
        const pos = e.selections[0]?.active;
        if (c && pos && this.panels.has(uri)) this.sendCursor(c, uri, pos.line, pos.character);
      }),
    );
  }

  /** Opens (or reveals) the preview of `doc`. */
  async open(doc: vscode.TextDocument): Promise<void> {
    const key = doc.uri.toString();
    const existing = this.panels.get(key);
    if (existing) {
      existing.reveal(this.api.ViewColumn.Beside, true);
      return;
    }
    const c = this.client();
    if (!c) throw new Error("the language server is not running");
    const url = interpretPreviewResult(await c.executeCommand(PREVIEW_COMMAND, previewArguments(key)));
    const external = (await this.api.env.asExternalUri(this.api.Uri.parse(url))).toString(true);
    const name = doc.uri.path.split("/").pop() ?? "preview";
    const panel = this.api.window.createWebviewPanel(
      "mimic.preview",
      `Preview: ${name}`,
      { viewColumn: this.api.ViewColumn.Beside, preserveFocus: true },
      { enableScripts: true, retainContextWhenHidden: true },
    );
    panel.webview.html = previewHtml(external, `MIMIC preview: ${name}`);
    this.panels.set(key, panel);
    panel.onDidDispose(() => this.panels.delete(key));
  }

  /** Whether `uri` has an open preview. */
  has(uri: string): boolean {
    return this.panels.has(uri);
  }

  dispose(): void {
    this.sendCursor.cancel();
    for (const panel of [...this.panels.values()]) panel.dispose();
    for (const s of this.subscriptions) s.dispose();
  }
}
