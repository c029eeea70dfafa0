#!/bin/sh
# fw_avr_size: fails if the AVR image is over budget.
#   check_avr_size.sh AVR_SIZE ELF FLASH_MAX_BYTES RAM_MAX_BYTES
# flash = .text + .data (initialisers live in flash); RAM = .data + .bss + .noinit.
set -eu
AVR_SIZE=$1; ELF=$2; FLASH_MAX=$3; RAM_MAX=$4
[ -f "$ELF" ] || { echo "fw_avr_size: $ELF not built"; exit 1; }
out=$("$AVR_SIZE" -A "$ELF")
sec() { echo "$out" | awk -v s="$1" '$1 == s { print $2; f = 1 } END { if (!f) print 0 }'; }
text=$(sec .text); data=$(sec .data); bss=$(sec .bss); noinit=$(sec .noinit)
flash=$((text + data)); ram=$((data + bss + noinit))
echo "$(basename "$ELF"): flash $flash / $FLASH_MAX bytes (text $text + data $data), RAM $ram / $RAM_MAX bytes (data $data + bss $bss + noinit $noinit)"
rc=0
[ "$flash" -le "$FLASH_MAX" ] || { echo "FAIL: flash over budget"; rc=1; }
[ "$ram" -le "$RAM_MAX" ] || { echo "FAIL: static RAM over budget"; rc=1; }
exit $rc
