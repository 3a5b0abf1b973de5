#!/usr/bin/env bash
# Loads the default model of every robot in a MuJoCo Menagerie checkout with
# `symdyn info` and prints one line per robot (ok, or the error), then a count.
#
#   scripts/menagerie_sweep.sh MENAGERIE_DIR [SYMDYN]
#
# SYMDYN is the symdyn binary (default: target/release/symdyn, built if absent).
# File names are always quoted: Menagerie is third-party data.
set -u
if [ $# -lt 1 ] || [ ! -d "$1" ]; then
    echo "usage: $0 MENAGERIE_DIR [SYMDYN]" >&2
    exit 2
fi
menagerie=$1
symdyn=${2:-target/release/symdyn}
if [ ! -x "$symdyn" ]; then
    cargo build --release --bin symdyn >&2 || exit 2
fi
# Robot directory and its default model (the Menagerie registry's), one a line.
models='agilex_piper piper.xml
agility_cassie cassie.xml
aloha aloha.xml
anybotics_anymal_b anymal_b.xml
anybotics_anymal_c anymal_c.xml
apptronik_apollo apptronik_apollo.xml
arx_l5 arx_l5.xml
berkeley_humanoid berkeley_humanoid.xml
bitcraze_crazyflie_2 cf2.xml
booster_t1 t1.xml
boston_dynamics_spot spot.xml
dynamixel_2r dynamixel_2r.xml
flexiv_rizon4 flexiv_rizon4.xml
flybody fruitfly.xml
fourier_n1 n1.xml
franka_emika_panda panda.xml
franka_fr3 fr3.xml
franka_fr3_v2 fr3v2.xml
google_barkour_v0 barkour_v0.xml
google_barkour_vb barkour_vb.xml
google_robot robot.xml
hello_robot_stretch stretch.xml
hello_robot_stretch_3 stretch.xml
i2rt_yam yam.xml
iit_softfoot softfoot.xml
kinova_gen3 gen3.xml
kuka_iiwa_14 iiwa14.xml
leap_hand left_hand.xml
low_cost_robot_arm low_cost_robot_arm.xml
pal_talos talos_position.xml
pal_tiago tiago_position.xml
pal_tiago_dual tiago_dual_position.xml
pndbotics_adam_lite adam_lite.xml
realsense_d435i d435i.xml
rethink_robotics_sawyer sawyer.xml
robot_soccer_kit robot_soccer_kit.xml
robotiq_2f85 2f85.xml
robotiq_2f85_v4 2f85.xml
robotis_op3 op3.xml
robotstudio_so101 so101.xml
shadow_dexee shadow_dexee.xml
shadow_hand left_hand.xml
skydio_x2 x2.xml
stanford_tidybot tidybot.xml
tetheria_aero_hand_open right_hand.xml
toddlerbot_2xc toddlerbot_2xc.xml
toddlerbot_2xm toddlerbot_2xm.xml
trossen_vx300s vx300s.xml
trossen_wx250s wx250s.xml
trs_so_arm100 so_arm100.xml
ufactory_lite6 lite6.xml
ufactory_xarm7 xarm7.xml
umi_gripper umi_gripper.xml
unitree_a1 a1.xml
unitree_g1 g1.xml
unitree_go1 go1.xml
unitree_go2 go2.xml
unitree_h1 h1.xml
unitree_z1 z1.xml
universal_robots_ur10e ur10e.xml
universal_robots_ur5e ur5e.xml
wonik_allegro left_hand.xml'
total=0
loaded=0
while read -r dir file; do
    total=$((total + 1))
    path="$menagerie/$dir/$file"
    if [ ! -f "$path" ]; then
        printf 'MISSING %s\n' "$dir/$file"
        continue
    fi
    if out=$("$symdyn" info -- "$path" 2>&1 >/dev/null); then
        loaded=$((loaded + 1))
        printf 'ok      %s (%s warning lines)\n' "$dir/$file" "$(printf '%s' "$out" | grep -c '^warning:')"
    else
        printf 'FAIL    %s: %s\n' "$dir/$file" "$(printf '%s' "$out" | grep -m1 '^error:')"
    fi
done <<<"$models"
printf '%d of %d load\n' "$loaded" "$total"
