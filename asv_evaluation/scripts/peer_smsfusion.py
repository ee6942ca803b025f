#!/usr/bin/env python3
"""Marine AHRS/AINS yardstick: smsfusion's AHRS and AINS on a simulated bag, beside IC/MB3D/MBCF.

A benchmark, not a test (CI never runs it). It reads the messages the stack's filters read from a
bag written by asv_simulation (/imu/data, /gps/fix, /compass/heading, /tf_static), runs
smsfusion's AHRS (IMU + heading) and AidedINS (IMU + GNSS position + heading) on them, scores both
against /ground_truth/odometry with the stack's error definitions (asv_evaluation/src/metrics.cpp:
estimates interpolated at the truth stamps, roll/pitch/yaw errors = differences of the ZYX Euler
angles of the ENU/FLU attitudes of base_link wrapped to [-pi, pi), e_pos = 3-D distance of
base_link) and prints them beside the figures of a process_bag output folder (its metrics.csv,
and its trajectories/*.tum for the horizontal medians), over the same time window.

It installs nothing. It needs smsfusion from PyPI, in a Python that also has Debian's rosbag:
    /usr/bin/python3 -m pip install --break-system-packages smsfusion
or a venv that still sees Debian's packages:
    /usr/bin/python3 -m venv --system-site-packages VENV && VENV/bin/pip install smsfusion

Usage:
    python3 peer_smsfusion.py --bag BAG --results DIR [--scenario YAML] [--fixed-accel-bias]
        BAG       a simulate_mission bag (asv_simulation)
        DIR       what `process_bag --output DIR` wrote for the same bag (metrics.csv)
        YAML      the bag's scenario, for the datum (local ENU origin) and gravity; default: the
                  shipped windy_waves.yaml, whose datum and gravity every shipped scenario shares
        --fixed-accel-bias  the AINS keeps the accelerometer bias at zero (smsfusion's default
                  ignore_bias_acc=True, 12 error states) instead of estimating it (15 states)
Exit status: 0 done, 1 missing input or a failed frame check, 2 usage error.
"""

import argparse
import math
import os
import sys

try:
    import numpy as np
    import yaml
except ImportError as error:
    sys.exit("peer_smsfusion.py: %s (numpy and PyYAML: apt-get install python3-numpy python3-yaml)"
             % error)
try:
    import rosbag
except ImportError as error:
    sys.exit("peer_smsfusion.py: cannot import rosbag (%s): run it with Debian's /usr/bin/python3 "
             "or a venv made with --system-site-packages" % error)
try:
    import smsfusion
except ImportError:
    sys.exit("peer_smsfusion.py: smsfusion is not installed. It is a benchmark-only dependency:\n"
             "    /usr/bin/python3 -m pip install --break-system-packages smsfusion\n"
             "or /usr/bin/python3 -m venv --system-site-packages VENV && VENV/bin/pip install "
             "smsfusion")

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SCENARIO = os.path.join(SCRIPT_DIR, "..", "..", "asv_simulation", "config", "scenarios",
                                "windy_waves.yaml")
MAX_GAP_S = 0.5  # longest stretch an estimate is interpolated across (asv_evaluation max_gap)
STACK_FILTERS = ("ic", "mb3d", "mbcf")

# What a user takes from an IMU's data sheet, not from this bag: the bias processes of a MEMS
# unit like the simulated one (turn-on bias within ~0.005 rad/s and 0.1 m/s^2, drifting by
# 5e-4 rad/s and 5e-3 m/s^2 over ten minutes). The white noise densities come from the bag's
# covariances.
GYRO_BIAS_STABILITY_RADPS = 5e-4
ACCEL_BIAS_STABILITY_MPS2 = 5e-3
BIAS_CORRELATION_TIME_S = 600.0
GYRO_TURN_ON_BIAS_STD_RADPS = 0.005
ACCEL_TURN_ON_BIAS_STD_MPS2 = 0.1
# The start-up tilt comes from one accelerometer sample, which waves and the hull's motion tilt
# by a few degrees. A body-fixed accelerometer bias and a body-fixed tilt look alike to a level
# vessel, so the prior decides how that first error splits between them: a wide attitude prior
# keeps the bias state from taking a lasting share.
ALIGNMENT_TILT_STD_RAD = math.radians(2.0)


# ================================================================================================
# Frames: the ONE place where the stack's conventions meet smsfusion's.
# The stack: map ENU, base_link FLU (REP-103), compass heading clockwise from north.
# smsfusion (nav_frame 'NED'): navigation frame NED, body frame FRD, unit quaternion [w, x, y, z]
# rotating body to navigation, specific force [m/s^2] and angular rate [rad/s] in the body frame,
# heading = ZYX yaw of the body in NED [rad] (head_degrees=False), positions [m] in NED.
# The body handed to smsfusion is base_link's axes in FRD with its origin at the IMU: the IMU's
# measurements are rotated by its mounting first, so the attitude is base_link's.
# ================================================================================================
NED_FROM_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # its own inverse
FRD_FROM_FLU = np.diag([1.0, -1.0, -1.0])                                       # its own inverse


def ned_from_enu(v_enu):
    """Vectors (..., 3) from ENU to NED (the same matrix maps NED back to ENU)."""
    return np.asarray(v_enu) @ NED_FROM_ENU.T


def ned_variances_from_enu(var_enu):
    """Per-axis variances (..., 3): the axes are swapped, the sign of up -> down does not matter."""
    return np.asarray(var_enu)[..., [1, 0, 2]]


def frd_from_flu(v_flu):
    """Body vectors (..., 3) from FLU to FRD (and back)."""
    return np.asarray(v_flu) @ FRD_FROM_FLU.T


def r_ned_frd_from_r_enu_flu(r_enu_flu):
    """Attitude (..., 3, 3) body->world from ENU/FLU to NED/FRD; the same map goes back."""
    return NED_FROM_ENU @ r_enu_flu @ FRD_FROM_FLU


def r_enu_flu_from_r_ned_frd(r_ned_frd):
    return NED_FROM_ENU @ r_ned_frd @ FRD_FROM_FLU


def ned_yaw_from_compass(heading_rad, compass_mount_yaw_flu_rad):
    """Heading of base_link as smsfusion's NED yaw, from the heading of compass_link.

    The compass reads its own x axis clockwise from north (= its NED yaw); compass_link is turned
    by compass_mount_yaw_flu_rad counter-clockwise about base_link's up axis, so base_link's
    clockwise heading is the reading plus that angle.
    """
    return wrap(heading_rad + compass_mount_yaw_flu_rad)


def wrap(angle_rad):
    """To [-pi, pi), as asv_evaluation's wrapAngle."""
    return np.mod(np.asarray(angle_rad) + math.pi, 2.0 * math.pi) - math.pi


def rotation_from_quaternion_wxyz(q):
    """(..., 4) [w, x, y, z] Hamilton unit quaternions -> (..., 3, 3) rotation matrices."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    r = np.empty(q.shape[:-1] + (3, 3))
    r[..., 0, 0] = 1 - 2 * (y * y + z * z)
    r[..., 0, 1] = 2 * (x * y - w * z)
    r[..., 0, 2] = 2 * (x * z + w * y)
    r[..., 1, 0] = 2 * (x * y + w * z)
    r[..., 1, 1] = 1 - 2 * (x * x + z * z)
    r[..., 1, 2] = 2 * (y * z - w * x)
    r[..., 2, 0] = 2 * (x * z - w * y)
    r[..., 2, 1] = 2 * (y * z + w * x)
    r[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return r


def quaternion_wxyz_from_rotation(r):
    """(3, 3) rotation -> [w, x, y, z] with w >= 0 (Shepperd's method)."""
    r = np.asarray(r, dtype=float)
    trace = np.trace(r)
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q if q[0] >= 0.0 else -q


def euler_zyx(r):
    """(..., 3, 3) body->world -> (..., 3) roll, pitch, yaw [rad] (asv_evaluation rollPitchYaw)."""
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    pitch = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def measurements_to_smsfusion(imu, gps, compass, mounts, local):
    """Every input in smsfusion's frames: specific force and rate of base_link's FRD axes at the
    IMU, lever arms from the CoG in FRD, fixes and their variances in local NED, headings as NED
    yaw of base_link."""
    imu_mount, gps_mount = mounts["imu_link"], mounts["gps_antenna"]
    compass_rpy = euler_zyx(mounts["compass_link"].rotation_flu[None])[0]
    if abs(compass_rpy[0]) > 1e-6 or abs(compass_rpy[1]) > 1e-6:
        print("note: compass_link is tilted in its mounting; only its yaw is applied")
    ned_llh = ned_from_enu(local.enu(gps["llh"][:, 0], gps["llh"][:, 1], gps["llh"][:, 2]))
    return {
        "f_frd": frd_from_flu(imu["accel"] @ imu_mount.rotation_flu.T),
        "w_frd": frd_from_flu(imu["gyro"] @ imu_mount.rotation_flu.T),
        "lever_imu_frd": frd_from_flu(imu_mount.translation_flu_m),
        "lever_gps_frd": frd_from_flu(gps_mount.translation_flu_m),
        "gps_ned": ned_llh,
        "gps_var_ned": ned_variances_from_enu(gps["var_enu"]),
        "yaw_ned": ned_yaw_from_compass(compass["heading"], compass_rpy[2]),
    }


def base_link_from_smsfusion(q_ned_frd, p_imu_ned, v_imu_ned, w_frd, lever_imu_frd):
    """smsfusion's state (body = base_link's FRD axes at the IMU) as base_link in ENU/FLU:
    attitude quaternions [w, x, y, z], CoG position and velocity [m, m/s] (or None)."""
    r_ned_frd = smsfusion_rotation(q_ned_frd)
    q_enu_flu = np.array([quaternion_wxyz_from_rotation(r)
                          for r in r_enu_flu_from_r_ned_frd(r_ned_frd)])
    if p_imu_ned is None:
        return q_enu_flu, None, None
    p_cog_ned = p_imu_ned - np.einsum("nij,j->ni", r_ned_frd, lever_imu_frd)
    v_cog_ned = v_imu_ned - np.einsum("nij,nj->ni", r_ned_frd, np.cross(w_frd, lever_imu_frd))
    return q_enu_flu, ned_from_enu(p_cog_ned), ned_from_enu(v_cog_ned)


def smsfusion_rotation(q_wxyz):
    """smsfusion's own body->navigation matrices of its [w, x, y, z] quaternions."""
    from smsfusion._transforms import _rot_matrix_from_quaternion
    return np.array([_rot_matrix_from_quaternion(np.asarray(q, dtype=float)) for q in q_wxyz])


class LocalEnu:
    """WGS84 geodetic -> local ENU at a datum, exact (as GeographicLib::LocalCartesian)."""

    A_M = 6378137.0
    F = 1.0 / 298.257223563

    def __init__(self, lat_deg, lon_deg, height_m):
        self.e2 = self.F * (2.0 - self.F)
        self.origin = self._ecef(lat_deg, lon_deg, height_m)
        lat, lon = math.radians(lat_deg), math.radians(lon_deg)
        self.r_enu_ecef = np.array([
            [-math.sin(lon), math.cos(lon), 0.0],
            [-math.sin(lat) * math.cos(lon), -math.sin(lat) * math.sin(lon), math.cos(lat)],
            [math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)]])

    def _ecef(self, lat_deg, lon_deg, height_m):
        lat, lon = np.radians(lat_deg), np.radians(lon_deg)
        n = self.A_M / np.sqrt(1.0 - self.e2 * np.sin(lat) ** 2)
        return np.stack([(n + height_m) * np.cos(lat) * np.cos(lon),
                         (n + height_m) * np.cos(lat) * np.sin(lon),
                         (n * (1.0 - self.e2) + height_m) * np.sin(lat)], axis=-1)

    def enu(self, lat_deg, lon_deg, height_m):
        return (self._ecef(lat_deg, lon_deg, height_m) - self.origin) @ self.r_enu_ecef.T


# ================================================================================================
# Inputs
# ================================================================================================
class Mount:
    def __init__(self, translation_flu_m, rotation_flu):
        self.translation_flu_m = np.asarray(translation_flu_m)
        self.rotation_flu = np.asarray(rotation_flu)  # child axes -> base_link FLU axes


def read_bag(path):
    """Every input stream as numpy arrays, stamps [s] from the headers."""
    if not os.path.isfile(path):
        raise SystemExit("peer_smsfusion.py: no bag at %s" % path)
    try:
        bag = rosbag.Bag(path)
    except Exception as error:  # rosbag raises its own exception types, all fatal here
        raise SystemExit("peer_smsfusion.py: cannot read %s: %s" % (path, error))
    topics = bag.get_type_and_topic_info().topics
    required = ("/imu/data", "/gps/fix", "/compass/heading", "/tf_static", "/ground_truth/odometry")
    missing = [t for t in required if t not in topics]
    if missing:
        raise SystemExit("peer_smsfusion.py: %s lacks %s" % (path, ", ".join(missing)))
    mounts = {}
    imu = {"t": [], "gyro": [], "accel": [], "gyro_var": [], "accel_var": [], "frame": set()}
    gps = {"t": [], "llh": [], "var_enu": [], "frame": set()}
    compass = {"t": [], "heading": [], "var": [], "true_north": set(), "frame": set()}
    truth = {"t": [], "p": [], "q": [], "v_body": [], "w_body": []}
    for topic, m, _ in bag.read_messages(topics=list(required)):
        if topic == "/tf_static":
            for tf in m.transforms:
                if tf.header.frame_id == "base_link":
                    tr, ro = tf.transform.translation, tf.transform.rotation
                    mounts[tf.child_frame_id] = Mount(
                        [tr.x, tr.y, tr.z], rotation_from_quaternion_wxyz([ro.w, ro.x, ro.y, ro.z]))
        elif topic == "/imu/data":
            imu["t"].append(m.header.stamp.to_sec())
            imu["frame"].add(m.header.frame_id)
            imu["gyro"].append([m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z])
            a = m.linear_acceleration
            imu["accel"].append([a.x, a.y, a.z])
            imu["gyro_var"].append(m.angular_velocity_covariance[0])
            imu["accel_var"].append(m.linear_acceleration_covariance[0])
        elif topic == "/gps/fix":
            if m.status.status < 0:
                continue  # no fix
            gps["t"].append(m.header.stamp.to_sec())
            gps["frame"].add(m.header.frame_id)
            gps["llh"].append([m.latitude, m.longitude, m.altitude])
            c = m.position_covariance  # ENU, row-major (REP-145)
            gps["var_enu"].append([c[0], c[4], c[8]])
        elif topic == "/compass/heading":
            compass["t"].append(m.header.stamp.to_sec())
            compass["frame"].add(m.header.frame_id)
            compass["heading"].append(m.heading)
            compass["var"].append(m.variance)
            compass["true_north"].add(m.true_north)
        else:
            truth["t"].append(m.header.stamp.to_sec())
            p, o = m.pose.pose.position, m.pose.pose.orientation
            truth["p"].append([p.x, p.y, p.z])
            truth["q"].append([o.w, o.x, o.y, o.z])
            v, w = m.twist.twist.linear, m.twist.twist.angular
            truth["v_body"].append([v.x, v.y, v.z])
            truth["w_body"].append([w.x, w.y, w.z])
    bag.close()
    for stream in (imu, gps, compass, truth):
        for key, value in stream.items():
            if isinstance(value, list):
                stream[key] = np.asarray(value, dtype=float)
    for frame in ("imu_link", "gps_antenna", "compass_link"):
        if frame not in mounts:
            raise SystemExit("peer_smsfusion.py: /tf_static has no base_link -> %s" % frame)
    for name, stream, frame in (("/imu/data", imu, "imu_link"), ("/gps/fix", gps, "gps_antenna"),
                                ("/compass/heading", compass, "compass_link")):
        if stream["frame"] != {frame}:
            raise SystemExit("peer_smsfusion.py: %s is stamped in %s, expected %s"
                             % (name, sorted(stream["frame"]), frame))
    if compass["true_north"] != {True}:
        raise SystemExit("peer_smsfusion.py: the compass is not referenced to true north")
    if np.any(compass["var"] <= 0.0):
        raise SystemExit("peer_smsfusion.py: /compass/heading has no variance")
    truth["r"] = rotation_from_quaternion_wxyz(truth["q"])
    truth["v_map"] = np.einsum("nij,nj->ni", truth["r"], truth["v_body"])
    return imu, gps, compass, truth, mounts


def read_scenario(path):
    with open(path) as f:
        s = yaml.safe_load(f)
    try:
        d = s["datum"]
        return (float(d["latitude"]), float(d["longitude"]), float(d["height"]),
                float(s["vessel"]["gravity"]))
    except (KeyError, TypeError) as error:
        raise SystemExit("peer_smsfusion.py: %s has no datum/vessel.gravity (%s)" % (path, error))


# ================================================================================================
# Interpolation and scoring (asv_evaluation's rules)
# ================================================================================================
def slerp(q0, q1, w):
    dot = np.sum(q0 * q1, axis=-1)
    q1 = np.where(dot[:, None] < 0.0, -q1, q1)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    small = theta < 1e-9
    s = np.where(small, 1.0, np.sin(theta))
    a = np.where(small, 1.0 - w, np.sin((1.0 - w) * theta) / s)
    b = np.where(small, w, np.sin(w * theta) / s)
    q = a[:, None] * q0 + b[:, None] * q1
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def interpolate(t_est, values, t, kind="linear"):
    """values of an estimate at stamps t: mask of valid stamps (inside, no gap > MAX_GAP_S)."""
    k = np.searchsorted(t_est, t)
    inside = (t >= t_est[0]) & (t <= t_est[-1])
    k = np.clip(k, 1, len(t_est) - 1)
    t0, t1 = t_est[k - 1], t_est[k]
    ok = inside & (t1 - t0 <= MAX_GAP_S)
    w = np.where(t1 > t0, (t - t0) / np.where(t1 > t0, t1 - t0, 1.0), 0.0)
    if kind == "slerp":
        out = slerp(values[k - 1], values[k], w)
    else:
        out = (1.0 - w)[:, None] * values[k - 1] + w[:, None] * values[k]
    return out, ok


def score(t_est, p_enu, q_enu_flu_wxyz, v_enu, truth, window):
    """The stack's figures of one estimate: RMS roll/pitch/yaw [deg], medians of e_pos, the
    horizontal distance [m] and e_vel [m/s], at the truth stamps inside window."""
    finite = np.ones(len(t_est), dtype=bool)
    for values in (p_enu, q_enu_flu_wxyz, v_enu):
        if values is not None:
            finite &= np.isfinite(values).all(axis=1)
    if not finite.all():  # a diverged filter is scored up to its last finite state
        last = np.argmin(finite) if not finite[0] else 0
        t_est = t_est[:last]
        p_enu, q_enu_flu_wxyz, v_enu = [None if v is None else v[:last]
                                        for v in (p_enu, q_enu_flu_wxyz, v_enu)]
        if len(t_est) < 2:
            return {}
    sel = (truth["t"] >= window[0]) & (truth["t"] <= window[1])
    t = truth["t"][sel]
    out = {}
    if q_enu_flu_wxyz is not None:
        q, ok = interpolate(t_est, q_enu_flu_wxyz, t, "slerp")
        e = wrap(euler_zyx(rotation_from_quaternion_wxyz(q[ok])) - euler_zyx(truth["r"][sel][ok]))
        rms = np.degrees(np.sqrt(np.mean(e ** 2, axis=0)))
        out.update(roll=rms[0], pitch=rms[1], yaw=rms[2])
    if p_enu is not None:
        p, ok = interpolate(t_est, p_enu, t)
        d = p[ok] - truth["p"][sel][ok]
        out.update(e_pos=np.median(np.linalg.norm(d, axis=1)),
                   horizontal=np.median(np.linalg.norm(d[:, :2], axis=1)))
    if v_enu is not None:
        v, ok = interpolate(t_est, v_enu, t)
        out["e_vel"] = np.median(np.linalg.norm(v[ok] - truth["v_map"][sel][ok], axis=1))
    return out


def read_stack(results_dir, truth, window):
    """IC/MB3D/MBCF figures from process_bag's metrics.csv (and trajectories/*.tum)."""
    path = os.path.join(results_dir, "metrics.csv")
    if not os.path.isfile(path):
        raise SystemExit("peer_smsfusion.py: no metrics.csv in %s (process_bag --output DIR)"
                         % results_dir)
    rows = {}
    with open(path) as f:
        header = f.readline().strip()
        if header != "metric,series,t,value":
            raise SystemExit("peer_smsfusion.py: %s: unexpected header %r" % (path, header))
        for line in f:
            metric, series, t, value = line.rstrip("\n").split(",")
            if metric in ("e_pos", "e_vel", "e_roll", "e_pitch", "e_yaw"):
                rows.setdefault((metric, series), []).append((float(t), float(value)))
    stack = {}
    for (metric, series), values in rows.items():
        a = np.asarray(values)
        a = a[(a[:, 0] >= window[0]) & (a[:, 0] <= window[1])]
        if len(a) == 0:
            continue
        figures = stack.setdefault(series, {})
        if metric in ("e_pos", "e_vel"):
            figures[metric] = np.median(np.abs(a[:, 1]))
        else:
            figures[metric[2:]] = math.degrees(math.sqrt(np.mean(a[:, 1] ** 2)))
    for series in list(stack):
        tum = os.path.join(results_dir, "trajectories", series + ".tum")
        if series != "gps" and os.path.isfile(tum):
            data = np.loadtxt(tum, ndmin=2)
            if len(data) > 1:
                stack[series]["horizontal"] = score(data[:, 0], data[:, 1:4], None, None, truth,
                                                    window)["horizontal"]
    return stack


# ================================================================================================
# The run
# ================================================================================================
def check(condition, what):
    if not condition:
        raise SystemExit("peer_smsfusion.py: frame check failed: " + what)


def frame_checks(imu_t, f_frd, w_frd, gps_t, gps_ned, lever_gps_frd, compass_t, yaw_ned, truth, g):
    """The conversions tested on the truth: gravity, angular rate, GNSS and heading must agree
    with the truth after the frame changes, within the sensors' noise and biases."""
    r_ned = r_ned_frd_from_r_enu_flu(truth["r"])
    # Round trip of the attitude map.
    check(np.allclose(r_enu_flu_from_r_ned_frd(r_ned[:10]), truth["r"][:10], atol=1e-12),
          "ENU/FLU -> NED/FRD -> ENU/FLU is not the identity")
    q_truth = np.array([quaternion_wxyz_from_rotation(r) for r in r_ned[::200]])
    check(np.allclose(smsfusion_rotation(q_truth), r_ned[::200], atol=1e-9),
          "this script's quaternions differ from smsfusion's")
    # Specific force: rotated to NED by the true attitude it is -g on the down axis (at rest up).
    idx = np.clip(np.searchsorted(truth["t"], imu_t), 0, len(truth["t"]) - 1)
    f_ned = np.einsum("nij,nj->ni", r_ned[idx], f_frd)
    mean_f = f_ned.mean(axis=0)
    check(abs(mean_f[2] + g) < 0.2 and np.hypot(mean_f[0], mean_f[1]) < 0.2,
          "mean specific force in NED %s, expected [0, 0, %.2f]" % (np.round(mean_f, 3), -g))
    # Angular rate: the IMU's, mounted and converted, against the truth's body rate in FRD.
    w_err = w_frd - frd_from_flu(truth["w_body"][idx])
    check(np.sqrt(np.mean(w_err ** 2)) < 0.05, "gyro differs from the truth's rate by %.3f rad/s"
          % np.sqrt(np.mean(w_err ** 2)))
    # GNSS: the fix minus the rotated lever arm is the truth's CoG (NED).
    jdx = np.clip(np.searchsorted(truth["t"], gps_t), 0, len(truth["t"]) - 1)
    cog_ned = gps_ned - np.einsum("nij,j->ni", r_ned[jdx], lever_gps_frd)
    gps_err = np.median(np.linalg.norm((cog_ned - ned_from_enu(truth["p"][jdx]))[:, :2], axis=1))
    check(gps_err < 10.0, "GNSS fixes are %.1f m from the truth: datum or lever arm wrong" % gps_err)
    # Heading: the compass converted to NED yaw against the truth's NED yaw.
    kdx = np.clip(np.searchsorted(truth["t"], compass_t), 0, len(truth["t"]) - 1)
    yaw_err = wrap(yaw_ned - euler_zyx(r_ned[kdx])[:, 2])
    check(np.sqrt(np.mean(yaw_err ** 2)) < math.radians(10.0),
          "heading differs from the truth's NED yaw by %.1f deg RMS"
          % math.degrees(np.sqrt(np.mean(yaw_err ** 2))))
    return {"specific_force_ned": mean_f, "gyro_rms_radps": float(np.sqrt(np.mean(w_err ** 2))),
            "gnss_horizontal_median_m": float(gps_err),
            "heading_mean_deg": math.degrees(float(np.mean(yaw_err))),
            "heading_std_deg": math.degrees(float(np.std(yaw_err)))}


def smsfusion_version():
    try:
        from importlib.metadata import version
        return version("smsfusion")
    except Exception:  # metadata missing in some installs; the figure is informative only
        return "?"


def run(args):
    lat, lon, height, g = read_scenario(args.scenario)
    imu, gps, compass, truth, mounts = read_bag(args.bag)
    local = LocalEnu(lat, lon, height)

    # ---- every measurement into smsfusion's frames (the Frames section, nothing else)
    m = measurements_to_smsfusion(imu, gps, compass, mounts, local)
    f_frd, w_frd, yaw_ned = m["f_frd"], m["w_frd"], m["yaw_ned"]
    lever_imu_frd, lever_gps_frd = m["lever_imu_frd"], m["lever_gps_frd"]  # from the CoG
    gps_ned, gps_var_ned = m["gps_ned"], m["gps_var_ned"]

    checks = frame_checks(imu["t"], f_frd, w_frd, gps["t"], gps_ned, lever_gps_frd, compass["t"],
                          yaw_ned, truth, g)

    dt = np.diff(imu["t"])
    fs = 1.0 / np.median(dt)
    # Density N of a sample's white noise of variance s^2 averaged over a period: s / sqrt(fs).
    gyro_n = math.sqrt(np.median(imu["gyro_var"]) / fs)
    accel_n = math.sqrt(np.median(imu["accel_var"]) / fs)
    err_gyro = {"N": gyro_n, "B": GYRO_BIAS_STABILITY_RADPS, "tau_cb": BIAS_CORRELATION_TIME_S}
    err_acc = {"N": accel_n, "B": ACCEL_BIAS_STABILITY_MPS2, "tau_cb": BIAS_CORRELATION_TIME_S}

    # ---- start once a heading and a fix exist; alignment from the first IMU sample
    start = max(compass["t"][0], gps["t"][0])
    k0 = int(np.searchsorted(imu["t"], start))
    ic = int(np.searchsorted(compass["t"], imu["t"][k0], side="right")) - 1
    ig = int(np.searchsorted(gps["t"], imu["t"][k0], side="right")) - 1
    f0 = f_frd[k0]
    roll0, pitch0 = math.atan2(-f0[1], -f0[2]), math.atan2(f0[0], math.hypot(f0[1], f0[2]))
    q0 = smsfusion.quaternion_from_euler([roll0, pitch0, yaw_ned[ic]], degrees=False)
    r0 = smsfusion_rotation([q0])[0]
    p0 = gps_ned[ig] - r0 @ (lever_gps_frd - lever_imu_frd)
    x0 = np.concatenate([p0, np.zeros(3), q0, np.zeros(6)])
    # The AHRS pulls its position towards zero (1000 m std pseudo-fixes): start it there.
    x0_ahrs = np.concatenate([np.zeros(6), q0, np.zeros(6)])
    att_var = ALIGNMENT_TILT_STD_RAD ** 2
    # Error-state order of AidedINS: position, velocity, attitude, [accel bias,] gyro bias.
    accel_bias_var = [] if args.fixed_accel_bias else [ACCEL_TURN_ON_BIAS_STD_MPS2 ** 2] * 3
    p0_ains = np.diag(np.concatenate([gps_var_ned[ig], [0.25] * 3, [att_var] * 3, accel_bias_var,
                                      [GYRO_TURN_ON_BIAS_STD_RADPS ** 2] * 3]))
    p0_ahrs = np.diag(np.concatenate([[1e6] * 3, [0.25] * 3, [att_var] * 3,
                                      [GYRO_TURN_ON_BIAS_STD_RADPS ** 2] * 3]))
    ains = smsfusion.AidedINS(fs, x0, p0_ains, err_acc, err_gyro, g=g, nav_frame="NED",
                              lever_arm=lever_gps_frd - lever_imu_frd,
                              ignore_bias_acc=args.fixed_accel_bias,
                              cold_start=False)
    ahrs = smsfusion.AHRS(fs, x0_ahrs, p0_ahrs, err_acc, err_gyro, g=g, nav_frame="NED",
                          cold_start=False)

    n = len(imu["t"]) - k0
    out_t = imu["t"][k0:]
    ains_q, ahrs_q = np.empty((n, 4)), np.empty((n, 4))
    ains_p, ains_v = np.empty((n, 3)), np.empty((n, 3))
    # The fix and heading used for the alignment are the first aiding, applied at k0.
    next_gps, next_compass = ig, ic
    for i, k in enumerate(range(k0, len(imu["t"]))):
        t_k = imu["t"][k]
        # Aiding that arrived since the last IMU sample is applied now, moved to t_k with the
        # current velocity and yaw rate (the fix is up to one IMU period old).
        pos = pos_var = heading = head_var = head_age = None
        while next_gps < len(gps["t"]) and gps["t"][next_gps] <= t_k:
            pos = gps_ned[next_gps] + ains.x_prior[3:6] * (t_k - gps["t"][next_gps])
            pos_var = gps_var_ned[next_gps]
            next_gps += 1
        while next_compass < len(compass["t"]) and compass["t"][next_compass] <= t_k:
            heading, head_age = yaw_ned[next_compass], t_k - compass["t"][next_compass]
            head_var = float(compass["var"][next_compass])
            next_compass += 1

        def head_now(f):  # the heading moved on by the filter's own yaw rate
            if heading is None:
                return None
            yaw_rate = (smsfusion_rotation([f.x_prior[6:10]])[0] @ w_frd[k])[2]
            return float(wrap(heading + yaw_rate * head_age))

        ains.update(f_frd[k], w_frd[k], degrees=False, pos=pos, pos_var=pos_var,
                    head=head_now(ains), head_var=head_var, head_degrees=False)
        ahrs.update(f_frd[k], w_frd[k], degrees=False, head=head_now(ahrs), head_var=head_var,
                    head_degrees=False)
        ains_q[i], ahrs_q[i] = ains.quaternion(), ahrs.quaternion()
        ains_p[i], ains_v[i] = ains.position(), ains.velocity()

    for name, q in (("AINS", ains_q), ("AHRS", ahrs_q)):
        bad = ~np.isfinite(q).all(axis=1)
        if bad.any():
            print("note: smsfusion %s diverged (non-finite state) at %.1f s; scored until then"
                  % (name, out_t[np.argmax(bad)] - truth["t"][0]))

    # ---- back to base_link in ENU/FLU (the final gyro bias serves the lever-arm velocity only)
    q_ains_enu, p_enu, v_enu = base_link_from_smsfusion(
        ains_q, ains_p, ains_v, w_frd[k0:] - ains.bias_gyro(), lever_imu_frd)
    q_ahrs_enu, _, _ = base_link_from_smsfusion(ahrs_q, None, None, None, None)

    window = (out_t[0], out_t[-1])
    ains_name = "smsfusion AINS" + (" (fixed accel bias)" if args.fixed_accel_bias else "")
    peers = {ains_name: score(out_t, p_enu, q_ains_enu, v_enu, truth, window),
             "smsfusion AHRS": score(out_t, None, q_ahrs_enu, None, truth, window)}
    stack = read_stack(args.results, truth, window)
    # Raw GNSS horizontally, judged at its fixes like the stack's gps series: the fix moved to
    # base_link with the truth's attitude.
    sel = (gps["t"] >= window[0]) & (gps["t"] <= window[1])
    r_truth_ned = r_ned_frd_from_r_enu_flu(truth["r"])
    jdx = np.clip(np.searchsorted(truth["t"], gps["t"][sel]), 1, len(truth["t"]) - 1)
    w = (gps["t"][sel] - truth["t"][jdx - 1]) / (truth["t"][jdx] - truth["t"][jdx - 1])
    p_truth = (1 - w)[:, None] * truth["p"][jdx - 1] + w[:, None] * truth["p"][jdx]
    cog = ned_from_enu(gps_ned[sel] - np.einsum("nij,j->ni", r_truth_ned[jdx], lever_gps_frd))
    if "gps" in stack:
        stack["gps"]["horizontal"] = np.median(np.linalg.norm((cog - p_truth)[:, :2], axis=1))

    print("bag %s (%.0f s), results %s, IMU %.1f Hz, datum %.6f %.6f %.1f m (%s), g %.3f"
          % (args.bag, truth["t"][-1] - truth["t"][0], args.results, fs, lat, lon, height,
             os.path.basename(args.scenario), g))
    print("frame checks on the truth: specific force in NED %s m/s^2, gyro vs truth %.4f rad/s "
          "RMS, GNSS at the CoG %.3f m (horizontal median), heading - truth %.3f +- %.3f deg"
          % (np.round(checks["specific_force_ned"], 3), checks["gyro_rms_radps"],
             checks["gnss_horizontal_median_m"], checks["heading_mean_deg"],
             checks["heading_std_deg"]))
    print("smsfusion %s: white noise from the bag (gyro %.2g rad/s/sqrt(Hz), accel %.2g "
          "m/s^2/sqrt(Hz)); window %.1f .. %.1f s after the bag's first truth stamp"
          % (smsfusion_version(), err_gyro["N"], err_acc["N"],
             window[0] - truth["t"][0], window[1] - truth["t"][0]))
    print()
    print("| series | roll RMS [deg] | pitch RMS [deg] | yaw RMS [deg] | e_pos median [m] "
          "| horizontal median [m] | e_vel median [m/s] |")
    print("|---|---|---|---|---|---|---|")

    def cell(d, key, fmt):
        return fmt % d[key] if key in d and d[key] == d[key] else "-"

    order = list(peers.items()) + [(s, stack[s]) for s in STACK_FILTERS if s in stack] + \
        [(s, stack[s]) for s in sorted(stack) if s not in STACK_FILTERS and s != "gps"] + \
        ([("gps (raw)", stack["gps"])] if "gps" in stack else [])
    for name, d in order:
        print("| %s | %s | %s | %s | %s | %s | %s |" % (
            name, cell(d, "roll", "%.3f"), cell(d, "pitch", "%.3f"), cell(d, "yaw", "%.3f"),
            cell(d, "e_pos", "%.3f"), cell(d, "horizontal", "%.3f"), cell(d, "e_vel", "%.3f")))
    return 0


def main():
    parser = argparse.ArgumentParser(
        description="smsfusion's AHRS and AINS on a simulated bag, beside IC/MB3D/MBCF "
                    "(benchmark only).")
    parser.add_argument("--bag", required=True, help="bag written by simulate_mission")
    parser.add_argument("--results", required=True,
                        help="process_bag --output folder of the same bag (metrics.csv)")
    parser.add_argument("--scenario", default=DEFAULT_SCENARIO,
                        help="scenario YAML of the bag: datum and gravity (default: %(default)s)")
    parser.add_argument("--fixed-accel-bias", action="store_true",
                        help="AINS without accelerometer-bias states (smsfusion's default)")
    args = parser.parse_args()
    if not os.path.isfile(args.scenario):
        parser.error("no scenario file at %s" % args.scenario)
    if not os.path.isdir(args.results):
        raise SystemExit("peer_smsfusion.py: no results folder %s" % args.results)
    if not os.path.isfile(os.path.join(args.results, "metrics.csv")):
        raise SystemExit("peer_smsfusion.py: no metrics.csv in %s (process_bag --output DIR)"
                         % args.results)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
