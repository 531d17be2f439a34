"""A MAVSDK-Python ground station (mavsdk 3.x, which ships mavsdk_server) flies
`rotorlab serve --mavlink`: Action arm and take-off, Offboard to a local NED point,
Action return to launch, then waits for the landing and the automatic disarm.

Prints `PORT <n>` (a free UDP port MAVSDK listens on: start the vehicle with
`--mavlink udpout:127.0.0.1:<n>`), then one JSON summary line. Any failure exits
non-zero with one line naming the step.

usage: mavsdk_flight.py [TARGET_N TARGET_E TARGET_D]
"""

import asyncio
import json
import math
import socket
import sys

from mavsdk import System
from mavsdk.offboard import PositionNedYaw


def free_port(kind):
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def fail(step, why):
    print(f"FAIL {step}: {why}", flush=True)
    sys.exit(1)


async def until(aiter, pred, step, timeout):
    try:
        async with asyncio.timeout(timeout):
            async for x in aiter:
                if pred(x):
                    return x
    except TimeoutError:
        fail(step, f"timed out after {timeout} s")


async def main():
    target = [float(x) for x in sys.argv[1:4]] if len(sys.argv) >= 4 else [5.0, 3.0, -2.0]
    port = free_port(socket.SOCK_DGRAM)
    drone = System(port=free_port(socket.SOCK_STREAM))
    print(f"PORT {port}", flush=True)
    await drone.connect(system_address=f"udpin://127.0.0.1:{port}")
    await until(drone.core.connection_state(), lambda s: s.is_connected, "connect", 60)
    await until(drone.telemetry.health(),
                lambda h: h.is_local_position_ok and h.is_global_position_ok and h.is_home_position_ok,
                "health", 60)

    await drone.action.set_takeoff_altitude(2.0)
    takeoff_alt = await drone.action.get_takeoff_altitude()
    if abs(takeoff_alt - 2.0) > 1e-6:
        fail("takeoff altitude", f"read back {takeoff_alt}")
    await drone.action.arm()
    await drone.action.takeoff()
    await until(drone.telemetry.position(), lambda p: p.relative_altitude_m > 1.8, "climb", 60)
    await until(drone.telemetry.flight_mode(), lambda m: str(m) == "HOLD", "hold after takeoff", 30)

    await drone.offboard.set_position_ned(PositionNedYaw(*target, 0.0))
    await drone.offboard.start()
    reached = await until(
        drone.telemetry.position_velocity_ned(),
        lambda pv: math.dist((pv.position.north_m, pv.position.east_m, pv.position.down_m), target) < 0.3,
        "fly to the point", 60)
    await drone.offboard.stop()

    await drone.action.return_to_launch()
    await until(drone.telemetry.in_air(), lambda a: not a, "land", 90)
    await until(drone.telemetry.armed(), lambda a: not a, "disarm", 30)
    final = await until(drone.telemetry.position_velocity_ned(), lambda pv: True, "final", 10)
    print(json.dumps({
        "reached": [reached.position.north_m, reached.position.east_m, reached.position.down_m],
        "final": [final.position.north_m, final.position.east_m, final.position.down_m],
    }), flush=True)


if __name__ == "__main__":
    asyncio.run(main())
