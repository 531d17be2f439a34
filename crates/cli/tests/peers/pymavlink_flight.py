"""A ground station flight against `rotorlab serve --mavlink`, written with pymavlink.

Listens on udpin:127.0.0.1:0 and prints `PORT <n>` so the caller can start the
vehicle with `--mavlink udpout:127.0.0.1:<n>`. Then: wait for the vehicle, read and
set a parameter, arm, take off to 2 m (NAV_TAKEOFF, altitude AMSL), fly to a local
NED point in OFFBOARD with SET_POSITION_TARGET_LOCAL_NED, return to launch, wait for
the landing and the automatic disarm. Every LOCAL_POSITION_NED received is written
to the telemetry CSV (time_boot_ms, x, y, z); a JSON summary goes to stdout's last
line. Any failure exits non-zero with one line naming the step.

usage: pymavlink_flight.py TELEMETRY_CSV [TARGET_N TARGET_E TARGET_D]
"""

import json
import math
import sys
import threading
import time

from pymavlink import mavutil

TIMEOUT_S = 120.0


def fail(step, why):
    print(f"FAIL {step}: {why}", flush=True)
    sys.exit(1)


def main():
    out_csv = sys.argv[1]
    target = [float(x) for x in sys.argv[2:5]] if len(sys.argv) >= 5 else [5.0, 3.0, -2.0]
    m = mavutil.mavlink_connection("udpin:127.0.0.1:0", source_system=255, source_component=190)
    print(f"PORT {m.port.getsockname()[1]}", flush=True)

    telemetry = open(out_csv, "w")
    telemetry.write("time_boot_ms,x,y,z\n")
    state = {"armed": False, "landed": None, "pos": None, "home_alt_mm": None,
             "texts": [], "acks": [], "max_alt": 0.0, "mode": None}
    lock = threading.Lock()
    stop = threading.Event()

    def heartbeat():
        while not stop.is_set():
            m.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS,
                                 mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            time.sleep(0.5)

    def pump(until, step, timeout=TIMEOUT_S):
        """Read messages until `until(state)` holds."""
        t0 = time.time()
        while time.time() - t0 < timeout:
            msg = m.recv_match(blocking=True, timeout=0.2)
            if msg is not None:
                handle(msg)
            with lock:
                if until(state):
                    return
        fail(step, f"timed out after {timeout} s; last state {state['pos']}, texts {state['texts'][-5:]}")

    def handle(msg):
        t = msg.get_type()
        with lock:
            if t == "HEARTBEAT" and msg.get_srcSystem() == 1:
                state["armed"] = bool(msg.base_mode & mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
                state["mode"] = msg.custom_mode
            elif t == "LOCAL_POSITION_NED":
                state["pos"] = (msg.x, msg.y, msg.z)
                state["max_alt"] = max(state["max_alt"], -msg.z)
                telemetry.write(f"{msg.time_boot_ms},{msg.x},{msg.y},{msg.z}\n")
            elif t == "GLOBAL_POSITION_INT":
                state["home_alt_mm"] = msg.alt - msg.relative_alt
            elif t == "EXTENDED_SYS_STATE":
                state["landed"] = msg.landed_state
            elif t == "STATUSTEXT":
                state["texts"].append(msg.text)
            elif t == "COMMAND_ACK":
                state["acks"].append((msg.command, msg.result))

    def command(cmd, params, step):
        with lock:
            state["acks"].clear()
        m.mav.command_long_send(1, 1, cmd, 0, *params)
        pump(lambda s: any(c == cmd for c, _ in s["acks"]), step, timeout=10)
        with lock:
            result = [r for c, r in state["acks"] if c == cmd][0]
        if result != mavutil.mavlink.MAV_RESULT_ACCEPTED:
            fail(step, f"command {cmd} answered {result}; texts {state['texts'][-3:]}")

    if m.wait_heartbeat(timeout=30) is None:
        fail("connect", "no HEARTBEAT from the vehicle in 30 s")
    threading.Thread(target=heartbeat, daemon=True).start()
    t_start = time.time()

    # Parameters: read one, set the take-off altitude.
    m.mav.param_request_read_send(1, 1, b"MIS_TAKEOFF_ALT", -1)
    got = m.recv_match(type="PARAM_VALUE", blocking=True, timeout=10)
    if got is None or got.param_id != "MIS_TAKEOFF_ALT":
        fail("param read", f"no PARAM_VALUE for MIS_TAKEOFF_ALT ({got})")
    m.mav.param_set_send(1, 1, b"MIS_TAKEOFF_ALT", 2.0, mavutil.mavlink.MAV_PARAM_TYPE_REAL32)
    got = m.recv_match(type="PARAM_VALUE", blocking=True, timeout=10)
    if got is None or abs(got.param_value - 2.0) > 1e-6:
        fail("param set", f"MIS_TAKEOFF_ALT not 2.0 after PARAM_SET ({got})")

    pump(lambda s: s["home_alt_mm"] is not None and s["pos"] is not None, "telemetry", timeout=10)
    home_alt = state["home_alt_mm"] / 1000.0

    command(mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, [1, 0, 0, 0, 0, 0, 0], "arm")
    pump(lambda s: s["armed"], "armed heartbeat", timeout=10)
    command(mavutil.mavlink.MAV_CMD_NAV_TAKEOFF,
            [0, 0, 0, float("nan"), float("nan"), float("nan"), home_alt + 2.0], "takeoff")
    pump(lambda s: s["pos"] is not None and s["pos"][2] < -1.8, "climb to 2 m", timeout=60)
    t_takeoff = time.time() - t_start

    # OFFBOARD: stream the setpoint first (PX4 refuses the mode without a stream).
    mask = 0b110111111000  # position only, yaw ignored, yaw rate ignored
    def send_target():
        m.mav.set_position_target_local_ned_send(0, 1, 1, mavutil.mavlink.MAV_FRAME_LOCAL_NED,
                                                 mask, *target, 0, 0, 0, 0, 0, 0, 0, 0)
    for _ in range(5):
        send_target()
        pump(lambda s: True, "stream", timeout=1)
        time.sleep(0.05)
    command(mavutil.mavlink.MAV_CMD_DO_SET_MODE, [1, 6, 0, 0, 0, 0, 0], "offboard")

    def near(s):
        send_target()
        p = s["pos"]
        return p is not None and math.dist(p, target) < 0.3
    pump(near, "fly to the point", timeout=60)
    reached = state["pos"]
    t_reached = time.time() - t_start

    command(mavutil.mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH, [0] * 7, "rtl")
    pump(lambda s: not s["armed"] and s["landed"] == mavutil.mavlink.MAV_LANDED_STATE_ON_GROUND,
         "land and disarm", timeout=90)
    final = state["pos"]
    stop.set()
    telemetry.close()
    print(json.dumps({
        "reached": reached, "final": final, "max_alt_m": state["max_alt"],
        "takeoff_s": t_takeoff, "reached_s": t_reached, "texts": state["texts"],
    }), flush=True)


if __name__ == "__main__":
    main()
