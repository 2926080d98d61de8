# Camera calibration (OpenCV pinhole + k1 k2 p1 p2 k3), read by rotamag::camera::loadCameraCalibration.
# x_cam = rotation * x_world + translation; pixels [px], translation [m].
# camera_left: one of the magnet rig's stereo pair (seed ch.4 sec.III: two Basler A602FC, 4.5 mm fixed-focal-
# length lenses, 30 frames/s). A602FC: 656 x 490 px of 9.9 um -> f = 4.5 mm / 9.9 um = 454.5 px. Looks down at
# 45 deg from the front left (azimuth -135 deg about +z) at the workspace point (0, 0, 10 mm) from 170 mm:
# 0.37 mm/px there, a 245 x 183 mm view. The magnet, up to 150 mm above the device, is >= 40 deg off this line
# of sight. Regenerate from checkerboard images with `rotamag calibrate-camera`.
camera_id: camera_left
width: 656
height: 490
camera_matrix: [454.5, 0, 328, 0, 454.5, 245, 0, 0, 1]   # K row-major [px]
distortion: [-0.12, 0.03, 0.0002, -0.0001, 0]            # k1 k2 p1 p2 k3 (short lens: ~ -7 % at the corners)
rotation: [0.707106781187, -0.707106781187, 0, -0.5, -0.5, -0.707106781187, 0.5, 0.5, -0.707106781187]  # camera_R_world
translation: [0, 0.00707106781187, 0.177071067812]      # camera_t_world [m]: camera at (-85, -85, 130.2) mm
