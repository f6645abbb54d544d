// The curves webview's HTML and the refresh debounce. No `vscode` import.

/** HTML of the curves panel. The SVG from the server is inlined; the CSP
 *  allows no script at all, so markup in it cannot run code. */
export function plotHtml(svg: string, title: string, cspSource: string): string {
  return webviewPage({
    title,
    csp: `default-src 'none'; img-src ${cspSource} data:; style-src 'unsafe-inline';`,
    style: `
  body { margin: 0; padding: 8px; background: var(--vscode-editor-background); color: var(--vscode-editor-foreground); }
  .curves svg { width: 100%; height: auto; background: white; }
  .error { color: var(--vscode-errorForeground); white-space: pre-wrap; font-family: var(--vscode-editor-font-family); }
`,
    body: `<div class="curves">${svg}</div>`,
  });
}

/** A webview's whole HTML document: its title (escaped here), its
 *  Content-Security-Policy, its style sheet and its body (markup as is). */
export function webviewPage(page: { title: string; csp: string; style: string; body: string }): string {
  return `<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="UTF-8">
<meta http-equiv="Content-Security-Policy" content="${page.csp}">
<title>${escapeHtml(page.title)}</title>
<style>${page.style}</style>
</head>
<body>
${page.body}
</body>
</html>`;
}

export function errorHtml(message: string, cspSource: string): string {
  return plotHtml(`<p class="error">${escapeHtml(message)}</p>`, "MIMIC curves", cspSource);
}

export function escapeHtml(s: string): string {
  return s.replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]!);
}

/** Calls `fn` once, `ms` after the last call of the returned function. */
export function debounce<A extends unknown[]>(fn: (...args: A) => void, ms: number) {
  let timer: ReturnType<typeof setTimeout> | undefined;
  const debounced = (...args: A) => {
    if (timer !== undefined) clearTimeout(timer);
    timer = setTimeout(() => {
      timer = undefined;
      fn(...args);
    }, ms);
  };
  debounced.cancel = () => {
    if (timer !== undefined) clearTimeout(timer);
    timer = undefined;
  };
  return debounced;
}

export const REFRESH_DEBOUNCE_MS = 300;
