# rotamag teleop (services/cli teleop_*, docs/cli.md "Teleop"): a gamepad drives one device. SI units.
device: swimmer1              # the device commanded (a planner device id)
input: /dev/input/event0      # the gamepad's evdev node (better: its /dev/input/by-id/...-event-joystick link)
rate_hz: 20                   # at most this many velocity commands per second (and at least, while moving)
command_timeout: 0.5          # s: each command's lease; the planner stops the motion when no newer one comes
                              #    (teleop killed or its dead-man released); >= 2 / rate_hz
input_timeout: 2.0            # s: no input event for this long -> zero velocity (a frozen or unplugged pad);
                              #    0 = never. A stick held perfectly still sends no events: nudge it to go on
deadman: BTN_TL               # held to move (left shoulder); released -> zero velocity at once
dead_zone: 0.1                # fraction of full deflection read as zero (stick drift)
speed_scale: 3.0e-4           # m/s at full deflection; the command's norm never exceeds it (planner max_speed 2e-3)
axes:                         # world axis <- device axis (linux/input-event-codes.h names)
  x: {axis: ABS_X}            # left stick right -> +x
  y: {axis: ABS_Y, invert: true}   # left stick up (negative) -> +y
  z: {axis: ABS_RY, invert: true}  # right stick up -> +z (up)
