# Camera calibration (OpenCV pinhole + k1 k2 p1 p2 k3), read by rotamag::camera::loadCameraCalibration.
# x_cam = rotation * x_world + translation; pixels [px], translation [m].
# camera0: lateral view of the vial along +y (like the seed's camera, ch.2 sec.4.1), 250 mm from the centre,
# f = 8000 px (~79 mm at 9.9 um pixels): 20 mm of workspace across 640 px, 31 um/px at the centre.
# Regenerate from checkerboard images with `rotamag calibrate-camera`.
camera_id: camera0
width: 640
height: 480
camera_matrix: [8000, 0, 320, 0, 8000, 240, 0, 0, 1]   # K row-major [px]
distortion: [-0.5, 0, 0.0001, -0.0001, 0]              # k1 k2 p1 p2 k3 (~0.5 px at the corners)
rotation: [1, 0, 0, 0, 0, -1, 0, 1, 0]                 # camera_R_world row-major: image right = +x, down = -z
translation: [0, 0, 0.25]                              # camera_t_world [m]: camera at (0, -0.25, 0)
