"""A small Language Server Protocol client over stdio (JSON-RPC with Content-Length frames), to
drive the real yaml-language-server from tests the way an editor does."""

from __future__ import annotations

import json
import queue
import subprocess
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tests.paths import ROOT

YAML_LANGUAGE_SERVER = ROOT / "tests/js/node_modules/yaml-language-server/bin/yaml-language-server"

Message = dict[str, Any]


class LanguageServer:
    """A language server process; answers its requests with ``settings`` for ``yaml``."""

    def __init__(self, command: list[str], root: Path, settings: Message) -> None:
        self.settings = settings
        self._process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                         stderr=subprocess.DEVNULL)
        self._messages: queue.Queue[Message | None] = queue.Queue()
        self._next_id = 0
        self.notifications: list[Message] = []
        threading.Thread(target=self._read, daemon=True).start()
        self.request("initialize", {
            "processId": None, "rootUri": root.as_uri(),
            "workspaceFolders": [{"uri": root.as_uri(), "name": root.name}],
            "capabilities": {
                "workspace": {"configuration": True, "didChangeConfiguration": {}},
                "textDocument": {"publishDiagnostics": {}, "completion": {
                    "completionItem": {"snippetSupport": False}}},
            },
        })
        self.notify("initialized", {})
        self.notify("workspace/didChangeConfiguration", {"settings": {"yaml": settings}})

    def _read(self) -> None:
        stream = self._process.stdout
        assert stream is not None
        while True:
            length = 0
            while (line := stream.readline()) not in (b"\r\n", b""):
                name, _, value = line.decode("ascii").partition(":")
                if name.lower() == "content-length":
                    length = int(value)
            if not line:
                self._messages.put(None)
                return
            self._messages.put(json.loads(stream.read(length)))

    def _send(self, message: Message) -> None:
        body = json.dumps({"jsonrpc": "2.0", **message}).encode("utf-8")
        stream = self._process.stdin
        assert stream is not None
        stream.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        stream.flush()

    def notify(self, method: str, params: Message) -> None:
        """Send a notification."""
        self._send({"method": method, "params": params})

    def request(self, method: str, params: Message, timeout: float = 30) -> Any:
        """Send a request and return its result, answering the server's own requests meanwhile."""
        self._next_id += 1
        ident = self._next_id
        self._send({"id": ident, "method": method, "params": params})
        reply = self.wait_for(lambda m: m.get("id") == ident and "method" not in m, timeout)
        assert "error" not in reply, reply
        return reply.get("result")

    def wait_for(self, wanted: Callable[[Message], bool], timeout: float = 30) -> Message:
        """The first message (a reply or notification) for which ``wanted`` holds."""
        deadline = time.monotonic() + timeout
        while True:
            try:
                message = self._messages.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                raise TimeoutError("the language server did not answer in time") from None
            if message is None:
                raise ConnectionError("the language server exited")
            if "method" in message and "id" in message:
                self._answer(message)
                continue
            if "method" in message:
                self.notifications.append(message)
            if wanted(message):
                return message

    def _answer(self, message: Message) -> None:
        result: Any = None
        if message["method"] == "workspace/configuration":
            result = [self.settings if item.get("section") == "yaml" else None
                      for item in message["params"]["items"]]
        self._send({"id": message["id"], "result": result})

    def open(self, path: Path, text: str) -> None:
        """Tell the server a document is open with ``text``."""
        self.notify("textDocument/didOpen", {"textDocument": {
            "uri": path.as_uri(), "languageId": "yaml", "version": 1, "text": text}})

    def diagnostics(self, path: Path, *, non_empty: bool = True,
                    timeout: float = 30) -> list[Message]:
        """The next diagnostics the server publishes for ``path`` (by default: non-empty)."""
        def published(message: Message) -> bool:
            return (message.get("method") == "textDocument/publishDiagnostics"
                    and message["params"]["uri"] == path.as_uri()
                    and (bool(message["params"]["diagnostics"]) or not non_empty))
        found: list[Message] = self.wait_for(published, timeout)["params"]["diagnostics"]
        return found

    def completion_labels(self, path: Path, line: int, character: int) -> list[str]:
        """The labels of the completion items at a position (0-based line and column)."""
        result = self.request("textDocument/completion", {
            "textDocument": {"uri": path.as_uri()},
            "position": {"line": line, "character": character}})
        items = result["items"] if isinstance(result, dict) else result or []
        return [item["label"] for item in items]

    def close(self) -> None:
        """Shut the server down and reap it."""
        try:
            self.request("shutdown", {}, timeout=10)
            self.notify("exit", {})
            self._process.wait(timeout=10)
        except (TimeoutError, ConnectionError, OSError, subprocess.TimeoutExpired):
            self._process.kill()
            self._process.wait()
        for stream in (self._process.stdin, self._process.stdout):
            if stream is not None:
                stream.close()
