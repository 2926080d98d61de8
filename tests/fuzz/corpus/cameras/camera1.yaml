# Camera calibration (OpenCV pinhole + k1 k2 p1 p2 k3), read by rotamag::camera::loadCameraCalibration.
# x_cam = rotation * x_world + translation; pixels [px], translation [m].
# camera1: the second, orthogonal lateral view along -x (stereo), 250 mm from the centre, f = 8000 px.
camera_id: camera1
width: 640
height: 480
camera_matrix: [8000, 0, 320, 0, 8000, 240, 0, 0, 1]   # K row-major [px]
distortion: [-0.4, 0, -0.0001, 0.0001, 0]              # k1 k2 p1 p2 k3
rotation: [0, 1, 0, 0, 0, -1, -1, 0, 0]                # camera_R_world row-major: image right = +y, down = -z
translation: [0, 0, 0.25]                              # camera_t_world [m]: camera at (0.25, 0, 0)
