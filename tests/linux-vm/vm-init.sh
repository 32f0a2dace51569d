#!/bin/busybox sh
# /init of the test VM: mounts the kernel file systems, loads the modules, creates the
# devices the test drives (vcan0, a gpio-sim chip with the two data-ready lines, an
# i2c-stub holding the magnetometer 0x30 and accelerometer 0x1d), runs vm_check and
# powers off. The host reads the one line "VMTEST-RESULT: ..." from the serial console.
/bin/busybox --install -s /bin
export PATH=/bin
fail() {
  echo "VMTEST-RESULT: FAIL setup: $*"
  poweroff -f
}
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp

while read -r ko; do
  case $ko in
    i2c-stub.ko) params="chip_addr=0x30,0x1d";;
    *) params="";;
  esac
  insmod "/lib/modules/$ko" $params || fail "insmod $ko"
done </etc/modules
mount -t configfs configfs /sys/kernel/config || fail "mount configfs"

# vcan0 (busybox ip knows no link kinds: vcan_add makes it over rtnetlink).
vcan_add vcan0 || fail "vcan_add vcan0"
ip link set vcan0 up || fail "ip link set vcan0 up"

# gpio-sim: one chip, one bank, line 0 = magnetometer data-ready, line 1 = accelerometer.
sim=/sys/kernel/config/gpio-sim/compass
mkdir "$sim" "$sim/bank0" "$sim/bank0/line0" "$sim/bank0/line1" || fail "gpio-sim configfs"
echo 2 >"$sim/bank0/num_lines"
echo mag_drdy >"$sim/bank0/line0/name"
echo acc_drdy >"$sim/bank0/line1/name"
echo 1 >"$sim/live" || fail "gpio-sim live"
chip=$(cat "$sim/bank0/chip_name")
simdev=$(cat "$sim/dev_name")
[ -c "/dev/$chip" ] || fail "no /dev/$chip"

# i2c-stub's adapter is the only I2C bus in this VM.
i2c=$(ls /dev/i2c-* 2>/dev/null | head -1)
[ -n "$i2c" ] || fail "no /dev/i2c-*"

args="--can vcan0 --gpiochip /dev/$chip --gpio-sysfs /sys/devices/platform/$simdev/$chip --i2c $i2c"
[ -x /bin/compass-linux ] && args="$args --compass-linux /bin/compass-linux"
case " $(cat /proc/cmdline) " in
  *" vmtest.require=compass-linux "*) args="$args --require-compass-linux";;
esac
mkdir -p /data
cd /data
vm_check $args
poweroff -f
