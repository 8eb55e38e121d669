#!/usr/bin/env python3
"""Counts the DIST1 values of the SICK capture, independently of the C++ driver.

Reads the pcapng block by block, reassembles the scanner-to-host TCP stream (source port 2112) by
sequence number, splits it into CoLa B frames (0x02020202, big-endian length, payload, XOR
checksum) and reads each LMDscandata telegram's DIST1 channel after its name: scale and offset
(float32), start angle (int32, 1/10000 deg), angular step (uint16), value count (uint16), values
(uint16, mm). Prints the figures that tests/drivers/sick_cola_b_test.cpp asserts.

Usage: count_dist1.py [CAPTURE]   (default: the capture beside this script)
"""
import os
import struct
import sys


def tcp_payloads(path, port):
    """(sequence number, payload) of every TCP segment sent from `port`."""
    data = open(path, "rb").read()
    at, endian = 0, "<"
    while at + 12 <= len(data):
        block_type = struct.unpack_from(endian + "I", data, at)[0]
        if block_type == 0x0A0D0D0A:  # section header: its byte-order magic fixes the endianness
            endian = "<" if data[at + 8:at + 12] == b"\x4d\x3c\x2b\x1a" else ">"
        block_len = struct.unpack_from(endian + "I", data, at + 4)[0]
        if block_type == 6:  # enhanced packet, assumed Ethernet link type
            captured = struct.unpack_from(endian + "I", data, at + 20)[0]
            frame = data[at + 28:at + 28 + captured]
            yield from tcp_segment(frame, port)
        at += block_len


def tcp_segment(frame, port):
    if len(frame) < 14 or struct.unpack_from(">H", frame, 12)[0] != 0x0800:
        return
    ip = frame[14:]
    header_len = (ip[0] & 0x0F) * 4
    total_len = struct.unpack_from(">H", ip, 2)[0]
    if ip[9] != 6:
        return
    tcp = ip[header_len:total_len]
    src_port, _, seq = struct.unpack_from(">HHI", tcp, 0)
    offset = (tcp[12] >> 4) * 4
    if src_port == port and len(tcp) > offset:
        yield seq, tcp[offset:]


def stream(path, port):
    segments = {}
    for seq, payload in tcp_payloads(path, port):
        segments.setdefault(seq, payload)  # a retransmission repeats a sequence number
    out, expected = bytearray(), None
    for seq in sorted(segments):
        payload = segments[seq]
        if expected is not None and seq < expected:
            payload = payload[expected - seq:]
        out += payload
        expected = seq + len(segments[seq])
    return bytes(out)


def frames(data):
    at = data.find(b"\x02\x02\x02\x02")
    while at >= 0 and at + 8 <= len(data):
        length = struct.unpack_from(">I", data, at + 4)[0]
        payload = data[at + 8:at + 8 + length]
        checksum = data[at + 8 + length] if at + 8 + length < len(data) else None
        xor = 0
        for b in payload:
            xor ^= b
        if len(payload) == length and checksum == xor:
            yield payload
        at = data.find(b"\x02\x02\x02\x02", at + 8 + length)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        here, "sick_scan_xd_tim7xx_16scans_cola_b.pcapng")
    telegrams = values = invalid = 0
    lo, hi = None, None
    for payload in frames(stream(path, 2112)):
        if not payload.startswith(b"sSN LMDscandata "):
            continue
        at = payload.find(b"DIST1")
        if at < 0:
            continue
        scale, offset, start, step, count = struct.unpack_from(">ffiHH", payload, at + 5)
        dist = struct.unpack_from(">%dH" % count, payload, at + 5 + 16)
        telegrams += 1
        values += count
        for v in dist:
            if v <= 2:  # 0..2: no echo or an error code, not a distance
                invalid += 1
            else:
                lo = v if lo is None else min(lo, v)
                hi = v if hi is None else max(hi, v)
    print("telegrams %d, DIST1 values %d, invalid (<= 2) %d, valid min %d mm, valid max %d mm"
          % (telegrams, values, invalid, lo, hi))


if __name__ == "__main__":
    main()
