active_device: swimmer1
devices: [calibration/swimmer1.yaml]
