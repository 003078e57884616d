#!/usr/bin/env python3
"""What a DDS domain puts on the loopback wire, for the DDS Security test.

  wire_capture.py write-emg CSV SECONDS RATE_HZ   a one-channel EMG CSV of a known pattern
  wire_capture.py capture OUT SECONDS DOMAIN      the UDP payloads of DOMAIN's ports on lo
  wire_capture.py count CAPTURE CSV               how many of the CSV's samples, in runs of
                                                  four, the capture holds in clear (float32)

capture opens a raw packet socket (AF_PACKET: root or CAP_NET_RAW) and exits 77 without one.
"""
import socket
import struct
import sys
import time

ETH_P_ALL = 0x0003
ETH_HEADER_BYTES = 14
IPPROTO_UDP = 17
UDP_HEADER_BYTES = 8
# RTPS port mapping (DDS-RTPS 2.2, 9.6.1.1): PB + DG * domain, and a domain spans DG ports.
RTPS_PORT_BASE = 7400
RTPS_DOMAIN_GAIN = 250
PATTERN_PERIOD = 100003  # a prime
RUN_SAMPLES = 4  # consecutive samples that count as "the pattern in clear" (16 bytes)


def pattern_volts(i):
    """Sample i of the pattern: within +-0.1 mV (an EMG-like amplitude), and no run of it
    repeats within PATTERN_PERIOD samples (50 s at 2 kHz)."""
    return 1e-4 * (((i * 7919) % PATTERN_PERIOD) / (PATTERN_PERIOD / 2.0) - 1.0)


def write_emg(path, seconds, rate_hz):
    n = int(round(float(seconds) * float(rate_hz)))
    with open(path, "w") as f:
        f.write("time_s,emg\n")
        for i in range(n):
            f.write("%.6f,%.9g\n" % (i / float(rate_hz), pattern_volts(i)))


def capture(out, seconds, domain):
    lo_port = RTPS_PORT_BASE + RTPS_DOMAIN_GAIN * int(domain)
    hi_port = lo_port + RTPS_DOMAIN_GAIN
    try:
        s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    except PermissionError:
        print("capture: a raw socket needs root or CAP_NET_RAW", file=sys.stderr)
        sys.exit(77)
    s.bind(("lo", 0))
    s.settimeout(0.2)
    end = time.monotonic() + float(seconds)
    packets = 0
    with open(out, "wb") as f:
        while time.monotonic() < end:
            try:
                frame, addr = s.recvfrom(65535)
            except socket.timeout:
                continue
            if addr[2] == socket.PACKET_OUTGOING:
                continue  # each loopback packet is seen twice: keep the incoming copy
            ip = frame[ETH_HEADER_BYTES:]
            if len(ip) < 20 or ip[0] >> 4 != 4 or ip[9] != IPPROTO_UDP:
                continue
            udp = ip[(ip[0] & 0x0F) * 4:]
            if len(udp) < UDP_HEADER_BYTES:
                continue
            dst = struct.unpack("!H", udp[2:4])[0]
            if lo_port <= dst < hi_port:
                f.write(udp[UDP_HEADER_BYTES:])
                packets += 1
    print("captured %d RTPS datagrams of domain %s" % (packets, domain))


def count(capture_path, csv_path):
    with open(capture_path, "rb") as f:
        wire = f.read()
    with open(csv_path) as f:
        next(f)
        volts = [float(line.split(",")[1]) for line in f]
    runs = 0
    for i in range(0, len(volts) - RUN_SAMPLES + 1, RUN_SAMPLES):
        run = struct.pack("<%df" % RUN_SAMPLES, *volts[i:i + RUN_SAMPLES])
        if run in wire:
            runs += 1
    print(runs)


if __name__ == "__main__":
    commands = {"write-emg": write_emg, "capture": capture, "count": count}
    if len(sys.argv) < 2 or sys.argv[1] not in commands:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    commands[sys.argv[1]](*sys.argv[2:])
