# Camera calibration (OpenCV pinhole + k1 k2 p1 p2 k3), read by rotamag::camera::loadCameraCalibration.
# x_cam = rotation * x_world + translation; pixels [px], translation [m].
# camera_right: the other of the magnet rig's stereo pair (Basler A602FC, 4.5 mm lens, f = 454.5 px), looking
# down at 45 deg from the front right (azimuth -45 deg) at (0, 0, 10 mm) from 170 mm; 60 deg between the two
# lines of sight (both 60 deg off the lumen axis x, so neither sees the capsule end-on).
camera_id: camera_right
width: 656
height: 490
camera_matrix: [454.5, 0, 328, 0, 454.5, 245, 0, 0, 1]   # K row-major [px]
distortion: [-0.11, 0.025, -0.0001, 0.0002, 0]           # k1 k2 p1 p2 k3
rotation: [0.707106781187, 0.707106781187, 0, 0.5, -0.5, -0.707106781187, -0.5, 0.5, -0.707106781187]  # camera_R_world
translation: [0, 0.00707106781187, 0.177071067812]      # camera_t_world [m]: camera at (85, -85, 130.2) mm
