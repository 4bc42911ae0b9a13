# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""A minimal WebSocket client for `pvr --serve` (RFC 6455, standard library only), for the tests
that talk to the server without a browser: they also need to send what no browser sends
(oversized, binary and broken messages).

    with ViewerClient(port) as c:
        hello = c.text()                  # the greeting, a dict
        c.send({"seq": 1, "view": [30, 20]})
        record, png, regions = c.frame()  # the frame's JSON record and its PNGs
"""
import base64
import json
import os
import socket
import struct
import subprocess
import re
import time

OP_TEXT, OP_BINARY, OP_CLOSE, OP_PING, OP_PONG = 1, 2, 8, 9, 10


class Closed(Exception):
    pass


class ViewerClient:
    def __init__(self, port, host="127.0.0.1", timeout=60.0):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET /ws HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                           f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(1)
            if not chunk:
                raise Closed("the server closed the connection during the handshake")
            head += chunk
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise Closed("handshake refused: " + head.split(b"\r\n", 1)[0].decode(errors="replace"))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        try:
            self.send_raw(OP_CLOSE, b"")
        except OSError:
            pass
        self.sock.close()

    def send_raw(self, opcode, payload, declared=None):
        """One masked frame; `declared` lies about the payload's length (for robustness tests)."""
        n = len(payload) if declared is None else declared
        head = bytes([0x80 | opcode])
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 65536:
            head += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self.sock.sendall(head + mask + masked)

    def send(self, message):
        self.send_raw(OP_TEXT, (message if isinstance(message, str) else json.dumps(message)).encode())

    def _exact(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise Closed("the server closed the connection")
            data += chunk
        return data

    def message(self):
        """(opcode, payload) of the next data message; pings are answered, a close raises Closed."""
        while True:
            b0, b1 = self._exact(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._exact(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._exact(8))[0]
            payload = self._exact(n)
            opcode = b0 & 0x0F
            if opcode == OP_PING:
                self.send_raw(OP_PONG, payload)
            elif opcode == OP_CLOSE:
                raise Closed("the server closed the connection")
            elif opcode in (OP_TEXT, OP_BINARY):
                return opcode, payload

    def text(self):
        opcode, payload = self.message()
        assert opcode == OP_TEXT, f"expected a text message, got opcode {opcode}"
        return json.loads(payload)

    def frame(self):
        """The next frame: (record, png, regions png or b''); text messages before it go to self.texts."""
        while True:
            opcode, payload = self.message()
            if opcode == OP_TEXT:
                self.texts.append(json.loads(payload))
                continue
            blocks, at = [], 0
            for _ in range(3):
                (n,) = struct.unpack_from("<I", payload, at)
                blocks.append(payload[at + 4:at + 4 + n])
                at += 4 + n
            return json.loads(blocks[0]), blocks[1], blocks[2]

    texts = []


def start_server(command, timeout=120.0):
    """Starts `command` (pvr --serve 0 ...) and returns (process, port) once it prints its URL."""
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + timeout
    while time.time() < deadline:
        line = proc.stdout.readline()
        if not line:
            raise RuntimeError("pvr --serve ended before serving: " + proc.stderr.read())
        m = re.search(r"at http://[0-9.]+:(\d+)/", line)
        if m:
            return proc, int(m.group(1))
    proc.kill()
    raise RuntimeError("pvr --serve did not print its URL in time")
