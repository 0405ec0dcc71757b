#!/usr/bin/env python3
"""Counts plaintext in the RTPS datagrams of one DDS domain seen on an interface.

  wire_capture.py IFACE DOMAIN STOPFILE OUT.json

Reads every frame on IFACE ("any": all of the namespace's) through a raw packet socket (needs root) until
STOPFILE exists, keeps the UDP payloads to the ports of DOMAIN
(7400 + 250 d .. + 249, unicast and multicast), and writes to OUT.json: the
number of datagrams, of authentication handshakes (class id
DDS:Auth:PKI-DH:1.0+Req/+Reply/+Final: they carry each side's certificate and
signed permissions, which name topics, in clear by DDS Security 1.1's design),
of other datagrams naming a swarm topic, and of datagrams holding the bytes of
the goal test_netns_secured.sh injects (x 2.71828, y -1.41421, little-endian doubles).
"""
import json
import os
import socket
import struct
import sys

iface, domain, stopfile, out = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
low = 7400 + 250 * domain
high = low + 249
topics = [b"swarm/state", b"swarm/vehicle_", b"swarm/mission/goal", b"swarm/agent_status", b"swarm/world_info"]
goal = [struct.pack("<d", 2.71828), struct.pack("<d", -1.41421)]
handshake = b"DDS:Auth:PKI-DH:1.0+"

s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(3))
if iface != "any":  # "any": every interface of the namespace (a bridge's ports see forwarded frames)
    s.bind((iface, 0))
s.settimeout(0.2)
counts = {"datagrams": 0, "handshakes": 0, "topic_names": 0, "goal_x": 0, "goal_y": 0}
with open(stopfile + ".ready", "w"):
    pass
while not os.path.exists(stopfile):
    try:
        frame = s.recv(70000)
    except socket.timeout:
        continue
    if len(frame) < 42 or frame[12:14] != b"\x08\x00" or frame[23] != 17:
        continue
    ihl = (frame[14] & 15) * 4
    udp = 14 + ihl
    port = int.from_bytes(frame[udp + 2:udp + 4], "big")
    if not low <= port <= high:
        continue
    payload = frame[udp + 8:]
    counts["datagrams"] += 1
    is_handshake = handshake in payload
    counts["handshakes"] += is_handshake
    if not is_handshake and any(t in payload for t in topics):
        counts["topic_names"] += 1
    counts["goal_x"] += goal[0] in payload
    counts["goal_y"] += goal[1] in payload
with open(out, "w") as f:
    json.dump(counts, f)
