# threaded_capsule.yaml — the threaded capsule-mockup of seed ch.4 (fig.4(d)), driven through the 22.2 mm PVC lumen
# by the rotating field of the actuator magnet. Read by the one device-file reader (rotamag::loadDeviceFile); the
# physics is rotamag::device::ThreadedCapsuleModel (docs/physics.md "Threaded capsule in a lumen"). The lumen comes
# from plant.yaml (`lumen:`); the capsule moves only in one.
# From the seed: the magnet (6.35 mm cube, N52, at the centre, dipole perpendicular to the axis) and the thread
# (pitch 7 mm, depth 1.5 mm). Everything else is an assumption, stated below.
type: threaded_capsule
device_id: capsule1

capsule:
  diameter: 20.0e-3      # over the thread crests [m] (assumed: 1.1 mm radial clearance in the 22.2 mm bore)
  length: 35.0e-3        # end to end [m] (assumed: a 2.6-turn thread between hemispherical ends of the 8.5 mm
                         # root radius)

thread:
  pitch: 7.0e-3          # [m] seed fig.4(d)
  depth: 1.5e-3          # [m] seed fig.4(d)
  handedness: right      # spin about +x_b advances along +x_b. Right-handed reproduces the seed's fig.6: with
                         # w_h = [0, -1, 0] the capsule travels towards -y (right to left in fig.6(a)-(c)), so the
                         # magnet at -y of it (fig.6(c)) pulls it forwards.

magnet:
  direction: [0, 0, 1]   # body frame, perpendicular to the capsule axis x_b (seed ch.4 sec.III)
  # 6.35 mm cube, N52 (Br ~ 1.45 T): m = Br V / mu0 = 0.296 A m^2 (as the rolling sphere's)
  moment: 0.296

mass: 6.0e-3             # [kg] (assumed: magnet 1.9 g + printed shell ~4 g); the lumen is dry, no buoyancy

# Lubricated wall friction (docs/physics.md): rotational drag c (seed ch.4 eq 18) and the thread's slip, at the
# reference load (the capsule's own weight, 0.059 N).
friction:
  rotational_drag: 1.2e-5   # c [N m s] (assumed: a friction torque of 6e-5 N m at 5 rad/s, mu ~ 0.1 at the crest
                            # radius under the weight; keeps 5 rad/s synchronous at 125 mm, ch.4 eq 20: 8 rad/s)
  thread_anisotropy: 0.0935 # wall friction along the thread / across it. With axial_drag below it gives the
                            # seed's fig.6(a) speed, 3.4 mm/s at 5 rad/s (61 % of the no-slip 5.57 mm/s)
  axial_drag: 0.587         # [N s/m] axial friction of the body besides the thread: the axial resistance
                            # A = 1.80 N s/m makes the mean axial magnetic force of fig.6(b)/(c) (2.5 mN) change
                            # the speed by 1.4 mm/s, the mean of the seed's -1.9 and +0.9 mm/s
  load_fraction: 0.5        # half the friction is proportional to the normal force (boundary), half is the
                            # lubricant film's (assumed; the seed does not separate them)
