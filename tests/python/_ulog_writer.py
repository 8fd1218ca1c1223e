"""A minimal PX4 ULog writer for the tests, from the ULog file format specification (PX4 user guide,
"ULog File Format"): the 16-byte header (magic "ULog" 0x01 0x12 0x35, version 1, uint64 start time in
us), a flag-bits message, information messages, one format message per topic, then the data section:
an add-logged-message per (topic, instance) and one data message per sample. Little-endian, packed
(no padding). Only the types the tests use."""
import struct

import numpy as np

_TYPES = {"uint64_t": "<u8", "int64_t": "<i8", "uint32_t": "<u4", "int32_t": "<i4", "uint16_t": "<u2",
          "int16_t": "<i2", "uint8_t": "u1", "int8_t": "i1", "float": "<f4", "double": "<f8", "bool": "u1"}


def _message(kind: bytes, payload: bytes) -> bytes:
    return struct.pack("<HB", len(payload), kind[0]) + payload


def _info(key_type: str, key: str, value: bytes) -> bytes:
    k = f"{key_type} {key}".encode()
    return _message(b"I", struct.pack("<B", len(k)) + k + value)


def write_ulog(path, topics, *, info=None, start_us=0):
    """Write a ULog file.

    topics: list of (name, fields, data, multi_id): ``fields`` a list of (type, field name, count)
    with the first ("uint64_t", "timestamp", 1); ``data`` a dict field name -> array (n,) or (n, count).
    info: dict key -> str (written as char[len])."""
    out = [b"ULog\x01\x12\x35\x01" + struct.pack("<Q", start_us)]
    out.append(_message(b"B", bytes(8) + bytes(8) + bytes(24)))  # compat, incompat flags, appended offsets
    for key, value in (info or {}).items():
        v = value.encode()
        out.append(_info(f"char[{len(v)}]", key, v))
    formats = {}
    for name, fields, _data, _mid in topics:
        if name in formats:
            continue
        text = ";".join(f"{t}[{c}] {f}" if c > 1 else f"{t} {f}" for t, f, c in fields) + ";"
        out.append(_message(b"F", f"{name}:{text}".encode()))
        formats[name] = fields
    for msg_id, (name, _fields, _data, mid) in enumerate(topics):
        out.append(_message(b"A", struct.pack("<BH", mid, msg_id) + name.encode()))
    for msg_id, (_name, fields, data, _mid) in enumerate(topics):
        n = len(data["timestamp"])
        payload = [(f, _TYPES[t], (c,)) if c > 1 else (f, _TYPES[t]) for t, f, c in fields]
        dt = np.dtype([("size", "<u2"), ("type", "u1"), ("id", "<u2")] + payload)
        rec = np.zeros(n, dtype=dt)
        rec["size"] = dt.itemsize - 3
        rec["type"] = ord("D")
        rec["id"] = msg_id
        for _t, f, _c in fields:
            rec[f] = data[f]
        out.append(rec.tobytes())
    with open(path, "wb") as fh:
        fh.write(b"".join(out))


SENSOR_COMBINED = [("uint64_t", "timestamp", 1), ("float", "gyro_rad", 3), ("uint32_t", "gyro_integral_dt", 1),
                   ("int32_t", "accelerometer_timestamp_relative", 1), ("float", "accelerometer_m_s2", 3),
                   ("uint32_t", "accelerometer_integral_dt", 1)]
SENSOR_XYZ = [("uint64_t", "timestamp", 1), ("uint64_t", "timestamp_sample", 1), ("uint32_t", "device_id", 1),
              ("float", "x", 1), ("float", "y", 1), ("float", "z", 1), ("float", "temperature", 1)]
VEHICLE_STATUS = [("uint64_t", "timestamp", 1), ("uint8_t", "arming_state", 1), ("uint8_t", "nav_state", 1)]


def flight(seed, *, rate=200.0, rest_before=90.0, flight_s=70.0, rest_after=90.0, armed_ground=10.0,
           gyro_n=1e-3, accel_n=2e-3):
    """A synthetic flight: at rest (disarmed) ``rest_before`` s, armed on the ground ``armed_ground`` s
    (motor vibration), flying ``flight_s`` s (turns and accelerations), armed on the ground again, then at
    rest ``rest_after`` s. White noise of densities ``gyro_n`` rad/s/sqrt(Hz), ``accel_n`` m/s^2/sqrt(Hz):
    per-sample standard deviations n * sqrt(rate). Returns (t_us, gyro n x 3, accel n x 3, status
    (t_us, arming_state), truth dict with the rest intervals in s)."""
    rng = np.random.default_rng(seed)
    total = rest_before + 2 * armed_ground + flight_s + rest_after
    n = int(total * rate)
    t = np.arange(n) / rate
    gyro = rng.normal(0, gyro_n * np.sqrt(rate), (n, 3)) + np.array([2e-3, -1e-3, 5e-4])
    accel = rng.normal(0, accel_n * np.sqrt(rate), (n, 3)) + np.array([0.05, -0.02, -9.80665])
    arm_t = rest_before
    fly0, fly1 = arm_t + armed_ground, arm_t + armed_ground + flight_s
    disarm_t = fly1 + armed_ground
    ground = ((t >= arm_t) & (t < fly0)) | ((t >= fly1) & (t < disarm_t))
    fly = (t >= fly0) & (t < fly1)
    gyro[ground] += rng.normal(0, 0.3, (ground.sum(), 3))
    accel[ground] += rng.normal(0, 1.5, (ground.sum(), 3))
    tf = t[fly] - fly0
    gyro[fly] += np.column_stack([0.6 * np.sin(0.7 * tf), 0.4 * np.sin(0.5 * tf + 1), 0.8 * np.sin(0.3 * tf)])
    accel[fly] += np.column_stack([2 * np.sin(0.4 * tf), 1.5 * np.cos(0.6 * tf), 1.0 * np.sin(1.1 * tf)])
    accel[fly] += rng.normal(0, 2.0, (fly.sum(), 3))
    t_us = (t * 1e6).astype(np.uint64) + 1_000_000
    st_t = np.array([0.5, arm_t, disarm_t]) * 1e6 + 1_000_000
    status = (st_t.astype(np.uint64), np.array([1, 2, 1], dtype=np.uint8))
    truth = {"before": (0.0, arm_t), "after": (disarm_t, total), "gyro_n": gyro_n, "accel_n": accel_n}
    return t_us, gyro, accel, status, truth


def write_flight(path, seed, *, raw=False, with_status=True, uuid="VEHICLE-1", **kw):
    """A flight (:func:`flight`) as a ULog: sensor_combined, or sensor_gyro / sensor_accel with ``raw``
    (the accelerometer at half the gyro's rate), with vehicle_status when ``with_status``."""
    t_us, gyro, accel, status, truth = flight(seed, **kw)
    n = len(t_us)
    if raw:
        topics = [("sensor_gyro", SENSOR_XYZ, {"timestamp": t_us + 50, "timestamp_sample": t_us,
                                               "device_id": np.full(n, 7), "x": gyro[:, 0], "y": gyro[:, 1],
                                               "z": gyro[:, 2], "temperature": np.full(n, 40.0)}, 0),
                  ("sensor_accel", SENSOR_XYZ, {"timestamp": t_us[::2] + 50, "timestamp_sample": t_us[::2],
                                                "device_id": np.full(n, 8)[::2], "x": accel[::2, 0],
                                                "y": accel[::2, 1], "z": accel[::2, 2],
                                                "temperature": np.full(n, 40.0)[::2]}, 0)]
    else:
        topics = [("sensor_combined", SENSOR_COMBINED,
                   {"timestamp": t_us, "gyro_rad": gyro, "gyro_integral_dt": np.full(n, 5000),
                    "accelerometer_timestamp_relative": np.zeros(n), "accelerometer_m_s2": accel,
                    "accelerometer_integral_dt": np.full(n, 5000)}, 0)]
    if with_status:
        topics.append(("vehicle_status", VEHICLE_STATUS, {"timestamp": status[0], "arming_state": status[1],
                                                          "nav_state": np.zeros(3)}, 0))
    write_ulog(path, topics, info={"sys_uuid": uuid, "ver_hw": "TEST_V1"}, start_us=1_000_000)
    return truth
