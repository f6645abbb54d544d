#!/usr/bin/env python3
"""A stand-in for mimic-ls that answers just enough LSP for e2e.lua.

It exists to test the *test*: editors/test.sh runs e2e.lua against it on every
run, so the harness (requests, waits, rename application, compile/plot
commands) is known to work before the real server is wired in with MIMIC_LS.
It knows nothing about MIMIC beyond a few text searches, and its answers are
canned: it is not a reference for the real server. Like the server, it reads
`mimic.toml` and `.xpr` files from disk once and again only after a
workspace/didChangeWatchedFiles event, and uses the editor's text of an open
`.xpr`.
"""

import json
import os
import re
import sys
from urllib.parse import unquote, urlparse

docs = {}
disk = {}  # path -> text as last read (None: missing)
init_rate = None
recent = None  # the program last opened, changed or asked about


def path_of(uri):
    return unquote(urlparse(uri).path)


def file_text(path):
    """An open document's text, else the file as last read from disk."""
    for uri, text in docs.items():
        if path_of(uri) == path:
            return text
    if path not in disk:
        try:
            with open(path) as f:
                disk[path] = f.read()
        except OSError:
            disk[path] = None
    return disk[path]


def bad_xpr_lines(text):
    lines = []
    for i, line in enumerate(text.split("\n")):
        words = re.sub(r"(#|//).*", "", line).split()
        if words and len(words) != 2:
            lines.append(i)
    return lines


def project(uri):
    return file_text(os.path.join(os.path.dirname(path_of(uri)), "mimic.toml")) or ""


def error(line, code, message):
    return {"range": {"start": {"line": line, "character": 0}, "end": {"line": line, "character": 1}},
            "severity": 1, "code": code, "source": "mimic", "message": message}


def send(msg):
    body = json.dumps(msg).encode()
    sys.stdout.buffer.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
    sys.stdout.buffer.flush()


def read():
    length = None
    while True:
        line = sys.stdin.buffer.readline()
        if not line:
            return None
        line = line.strip()
        if not line:
            break
        if line.lower().startswith(b"content-length:"):
            length = int(line.split(b":")[1])
    return json.loads(sys.stdin.buffer.read(length))


def publish(uri):
    diags = []
    if uri.endswith(".xpr"):
        diags = [error(i, "E0401", "malformed line") for i in bad_xpr_lines(docs[uri])]
    else:
        # Like the server, a broken mimic.toml gets its error itself (see
        # publish_projects), not the programs.
        for i, line in enumerate(docs[uri].split("\n")):
            for m in re.finditer(r"\bjwa\b", line):
                diags.append({
                    "range": {"start": {"line": i, "character": m.start()},
                              "end": {"line": i, "character": m.end()}},
                    "severity": 1, "code": "E0101", "source": "mimic",
                    "message": "unknown name `jwa`",
                })
            if line.startswith("def broken"):
                diags.append({
                    "range": {"start": {"line": i, "character": 13}, "end": {"line": i, "character": 16}},
                    "severity": 1, "code": "E0301", "source": "mimic",
                    "message": "a fade cannot take oscillation parameters (min)",
                })
            m = re.match(r'defxpr \w+ "([^"]+)"', line)
            if m:
                text = file_text(os.path.join(os.path.dirname(path_of(uri)), m.group(1)))
                if text is None or bad_xpr_lines(text):
                    diags.append(error(i, "E0404", "the expression file has errors"))
    send({"jsonrpc": "2.0", "method": "textDocument/publishDiagnostics",
          "params": {"uri": uri, "diagnostics": diags}})


def publish_projects():
    """The error of each broken mimic.toml beside an open program, with the
    programs as related locations; an empty list for the others."""
    users = {}
    for uri in docs:
        if not uri.endswith(".xpr"):
            toml = os.path.join(os.path.dirname(path_of(uri)), "mimic.toml")
            users.setdefault(toml, []).append(uri)
    for toml, programs in users.items():
        diags = []
        if 'profile = "nope"' in (file_text(toml) or ""):
            diag = error(1, "E0701", "unknown profile `nope`")
            zero = {"line": 0, "character": 0}
            diag["relatedInformation"] = [
                {"location": {"uri": p, "range": {"start": zero, "end": zero}},
                 "message": "uses this project file"} for p in programs]
            diags.append(diag)
        send({"jsonrpc": "2.0", "method": "textDocument/publishDiagnostics",
              "params": {"uri": "file://" + toml, "diagnostics": diags}})


def publish_all():
    for uri in list(docs):
        publish(uri)
    publish_projects()


def word_at(text, line, character):
    row = text.split("\n")[line]
    for m in re.finditer(r"[A-Za-z_]\w*", row):
        if m.start() <= character <= m.end():
            return m.group()
    return None


def handle(msg):
    global init_rate, recent
    method, params = msg.get("method"), msg.get("params") or {}
    if method == "initialize":
        init_rate = ((params.get("initializationOptions") or {}).get("mimic") or {}).get("rate")
        return {"capabilities": {
            "textDocumentSync": 1, "hoverProvider": True, "renameProvider": True, "codeActionProvider": True,
            "codeLensProvider": {"resolveProvider": False},
            "executeCommandProvider": {"commands": ["mimic.compile", "mimic.plot", "mimic.preview"]},
        }, "serverInfo": {"name": "mock-mimic-ls"}}
    uri = (params.get("textDocument") or {}).get("uri", "")
    if uri in docs and not uri.endswith(".xpr") or method == "textDocument/didOpen":
        recent = uri if not uri.endswith(".xpr") else recent
    if method == "textDocument/didOpen":
        docs[params["textDocument"]["uri"]] = params["textDocument"]["text"]
        publish_all()
    elif method == "textDocument/didChange":
        docs[params["textDocument"]["uri"]] = params["contentChanges"][-1]["text"]
        publish_all()
    elif method == "textDocument/didClose":
        path = path_of(params["textDocument"]["uri"])
        docs.pop(params["textDocument"]["uri"], None)
        disk.pop(path, None)  # read again from disk
        publish_all()
    elif method == "workspace/didChangeWatchedFiles":
        for change in params["changes"]:
            disk.pop(path_of(change["uri"]), None)
        publish_all()
    elif method == "textDocument/hover":
        text = docs[params["textDocument"]["uri"]]
        pos = params["position"]
        ch = text.split("\n")[pos["line"]][pos["character"]]
        value = {"[": "**parallel** 0 s → 132 s", "{": "**sequence** 0 s → 262 s"}.get(ch)
        return {"contents": {"kind": "markdown", "value": value}} if value else None
    elif method == "textDocument/codeLens":
        zero = {"line": 2, "character": 0}
        # As the server does: the lens on `main` opens the live preview.
        return [{"range": {"start": zero, "end": zero},
                 "command": {"title": "main · sequence 0 s → 262 s · preview", "command": "mimic.preview",
                             "arguments": [{"uri": params["textDocument"]["uri"]}]}}]
    elif method == "textDocument/codeAction":
        uri = params["textDocument"]["uri"]
        actions = []
        for d in params["context"]["diagnostics"]:
            if d.get("code") == "E0101":
                actions.append({"title": "Change to `jaw`", "kind": "quickfix", "isPreferred": True,
                                "diagnostics": [d],
                                "edit": {"changes": {uri: [{"range": d["range"], "newText": "jaw"}]}}})
        return actions
    elif method == "textDocument/rename":
        uri = params["textDocument"]["uri"]
        text = docs[uri]
        name = word_at(text, params["position"]["line"], params["position"]["character"])
        edits = []
        for i, row in enumerate(text.split("\n")):
            for m in re.finditer(r"\b%s\b" % re.escape(name), row):
                edits.append({"range": {"start": {"line": i, "character": m.start()},
                                        "end": {"line": i, "character": m.end()}},
                              "newText": params["newName"]})
        return {"changes": {uri: edits}}
    elif method == "workspace/executeCommand":
        # No argument (Helix): the program last used.
        arg = (params.get("arguments") or [None])[0] or {}
        if isinstance(arg, str):
            arg = {"uri": arg}
        arg = dict(arg)
        arg.setdefault("uri", recent)
        arg.setdefault("format", "json")
        if params["command"] == "mimic.plot":
            return {"svg": '<svg xmlns="http://www.w3.org/2000/svg"></svg>'}
        if params["command"] == "mimic.preview":
            return {"url": "http://127.0.0.1:9/00000000000000000000000000000000/"}
        text = {
            "json": '{"duration": 262, "rate": %s, "tracks": {"eyelid_right": [], "jaw": []}}' % (
                init_rate or (re.findall(r"^rate = (\S+)", project(arg["uri"]), re.M) or ["60"])[0]),
            "livelink": "Timecode,BlendShapeCount,EyeBlinkLeft\n00:00:00:00.000,61,0\n",
            "gltf": '{"asset": {"version": "2.0"}}',
        }.get(arg["format"], "time,eyelid_right,jaw\n0,0,0\n")
        if arg.get("output", "").endswith(".glb"):
            # The server writes a binary glTF only to a file.
            with open(arg["output"], "wb") as f:
                f.write(b"glTF\x02\x00\x00\x00\x0c\x00\x00\x00")
            return {"written": arg["output"]}
        if arg.get("output"):
            with open(arg["output"], "w") as f:
                f.write(text)
            return {"written": arg["output"]}
        return {"text": text}
    elif method == "shutdown":
        return None
    elif method == "exit":
        sys.exit(0)
    return None


def main():
    while True:
        msg = read()
        if msg is None:
            return
        result = handle(msg)
        if "id" in msg and "method" in msg:
            send({"jsonrpc": "2.0", "id": msg["id"], "result": result})


if __name__ == "__main__":
    main()
