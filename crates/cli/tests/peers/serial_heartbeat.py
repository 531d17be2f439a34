"""A serial MAVLink peer on a pseudo-terminal (Python standard library only).

Opens a pty pair, prints `PTY <path of the slave end>` for the vehicle to open as
`serial:<path>:57600`, then reads the master end for up to 30 s and prints
`HEARTBEAT <system id>` at the first MAVLink 2 HEARTBEAT frame (magic 0xFD, message
id 0), or exits non-zero.
"""

import os
import pty
import select
import sys
import termios
import time
import tty


def main():
    master, slave = pty.openpty()
    tty.setraw(slave)
    attrs = termios.tcgetattr(slave)
    attrs[4] = attrs[5] = termios.B57600
    termios.tcsetattr(slave, termios.TCSANOW, attrs)
    print(f"PTY {os.ttyname(slave)}", flush=True)
    buf = b""
    end = time.time() + 30
    while time.time() < end:
        r, _, _ = select.select([master], [], [], 0.5)
        if not r:
            continue
        try:
            buf += os.read(master, 4096)
        except OSError:
            time.sleep(0.1)
            continue
        i = buf.find(b"\xfd")
        while i >= 0 and len(buf) >= i + 10:
            msgid = buf[i + 7] | (buf[i + 8] << 8) | (buf[i + 9] << 16)
            if msgid == 0:
                print(f"HEARTBEAT {buf[i + 5]}", flush=True)
                return
            i = buf.find(b"\xfd", i + 1)
        buf = buf[-512:]
    print("FAIL no HEARTBEAT on the serial line in 30 s", flush=True)
    sys.exit(1)


if __name__ == "__main__":
    main()
