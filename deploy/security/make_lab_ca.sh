#!/usr/bin/env bash
# rotamag DDS-Security enrolment (docs/security.md). Creates a lab's identity CA and permissions CA, the signed
# governance document, and per service a certificate + key and a permissions document signed by the permissions CA
# (OMG DDS-Security 1.1: builtin PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC crypto,
# as Fast DDS 2.9 implements them).
#
#   make_lab_ca.sh init   DIR                  new CAs + governance in DIR (refuses to overwrite a CA)
#   make_lab_ca.sh enrol  DIR NAME ROLE[,ROLE] new key + certificate (CN=NAME) + permissions for the roles
#   make_lab_ca.sh grant  DIR NAME ROLE[,ROLE] new permissions for DIR/identities/NAME/cert.pem (change of role)
#   make_lab_ca.sh lab    DIR                  init + enrol every shipped service (the table below)
#   make_lab_ca.sh roles                       prints what each role may write
#
# Layout a service reads (ROTAMAG_SECURITY_DIR=DIR, identity = ROTAMAG_SECURITY_IDENTITY or the service's name):
#   DIR/ca/identity_ca.pem  DIR/ca/permissions_ca.pem  DIR/governance.p7s
#   DIR/identities/NAME/{cert.pem,key.pem,permissions.p7s}
# The CA private keys (DIR/ca/*.key) never go to a host that runs a service.
set -euo pipefail
set -f  # no globbing: topic patterns (rotamag/bench/*) are written as they are, never expanded against files

# Days a certificate / permissions grant is valid.
VALID_DAYS=${ROTAMAG_SECURITY_VALID_DAYS:-3650}
ORG=${ROTAMAG_SECURITY_ORG:-rotamag-lab}

# What each role may WRITE (publish). Everyone may read every rotamag topic (governance: read access control off;
# data and submessages encrypted, so only authenticated participants of this CA hold the keys).
# Every identity may write its own rotamag/health and the simulated clock's rotamag/clock/ack. Planners and drives
# answer operator commands on rotamag/operator/ack (docs/cli.md "Acknowledgements").
# latency: the ping/pong topics of tests/benchmarks/bench_dds_latency only.
declare -A ROLE_TOPICS=(
  [planner]="rotamag/field/setpoint rotamag/magnet/setpoint rotamag/planner/status rotamag/magnet/planner_status rotamag/operator/ack"
  [drive]="rotamag/coil/command rotamag/magnet/command rotamag/drive/status rotamag/magnet/drive_status rotamag/operator/ack"
  [plant]="rotamag/coil/state rotamag/magnet/state rotamag/device/ground_truth rotamag/camera/frame rotamag/camera/calibration rotamag/clock/tick"
  [amplifier]="rotamag/coil/state rotamag/magnet/state"
  [camera]="rotamag/camera/frame rotamag/camera/calibration"
  [localization]="rotamag/device/pose"
  [operator]="rotamag/drive/control rotamag/device/velocity_command rotamag/device/goal rotamag/magnet/task"
  [observer]=""
  [latency]="rotamag/bench/*"
)
COMMON_TOPICS="rotamag/health rotamag/clock/ack"

# The shipped services (Node service names) and their roles. Planner primary and standby are two identities.
LAB_IDENTITIES=(
  "plant-sim:plant"
  "coil-drive:drive"
  "motor-drive:drive"
  "localization:localization"
  "field-planner:planner"
  "field-planner-standby:planner"
  "rotamag-cli:operator"
  "rotamag-cli-status:operator"
  "rotamag-cli-monitor:observer"
  "rotamag-teleop:operator"
  "rotamag-replay:operator"
  "scenario:operator"
  "bench:observer"
  "rotamag-calibrate:planner"
  "latency-bench:latency"
)

die() { echo "make_lab_ca.sh: $*" >&2; exit 2; }
quiet() { "$@" > /dev/null 2>&1 || { "$@"; exit 1; }; }  # openssl chatter only on failure

check_roles() {
  local r
  IFS=',' read -ra rs <<< "$1"
  [ "${#rs[@]}" -gt 0 ] || die "no role given (roles: ${!ROLE_TOPICS[*]})"
  for r in "${rs[@]}"; do
    [ -n "${ROLE_TOPICS[$r]+set}" ] || die "unknown role '$r' (roles: ${!ROLE_TOPICS[*]})"
  done
}

check_name() {
  [[ "$1" =~ ^[A-Za-z0-9][A-Za-z0-9._-]*$ ]] || die "identity name '$1' must be [A-Za-z0-9._-]+ (it is the CN)"
}

new_ca() {  # DIR/ca/NAME.{key,pem}, self-signed, ECDSA P-256 (PKI-DH: ECDSA-SHA256)
  local dir=$1 name=$2 cn=$3
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$dir/ca/$name.key"
  chmod 600 "$dir/ca/$name.key"
  quiet openssl req -x509 -new -key "$dir/ca/$name.key" -sha256 -days "$VALID_DAYS" \
    -subj "/O=$ORG/CN=$cn" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" -out "$dir/ca/$name.pem"
}

smime_sign() {  # IN.xml -> OUT.p7s, signed by the permissions CA (clear-signed S/MIME, as Fast DDS reads it)
  local dir=$1 in=$2 out=$3
  quiet openssl smime -sign -in "$in" -text -out "$out" -signer "$dir/ca/permissions_ca.pem" \
    -inkey "$dir/ca/permissions_ca.key"
}

write_governance() {
  local dir=$1
  cat > "$dir/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- rotamag governance (docs/security.md): every participant authenticates; discovery, liveliness and every rotamag
     topic's submessages and payloads are encrypted; writing a rotamag topic needs a grant in the writer's permissions;
     reading is open to every authenticated participant. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>rotamag/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>false</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <!-- Anything else (Fast DDS statistics topics): authenticated participants only, encrypted, no grants. -->
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>false</enable_read_access_control>
          <enable_write_access_control>false</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  smime_sign "$dir" "$dir/governance.xml" "$dir/governance.p7s"
}

cmd_init() {
  local dir=$1
  [ ! -e "$dir/ca/identity_ca.key" ] || die "$dir already holds a CA (remove it first, or enrol into it)"
  mkdir -p "$dir/ca" "$dir/identities"
  new_ca "$dir" identity_ca "rotamag identity CA"
  new_ca "$dir" permissions_ca "rotamag permissions CA"
  write_governance "$dir"
  echo "CA in $dir/ca (keep the *.key files off the service hosts); governance: $dir/governance.p7s"
}

need_ca() {
  [ -r "$1/ca/identity_ca.key" ] && [ -r "$1/ca/permissions_ca.key" ] ||
    die "$1 has no CA (run: make_lab_ca.sh init $1)"
}

cmd_grant() {  # permissions.xml/.p7s for the certificate in DIR/identities/NAME
  local dir=$1 name=$2 roles=$3
  check_name "$name"
  check_roles "$roles"
  need_ca "$dir"
  local id="$dir/identities/$name"
  [ -r "$id/cert.pem" ] || die "$id/cert.pem missing (enrol $name first)"
  local subject
  subject=$(openssl x509 -in "$id/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  local topics="$COMMON_TOPICS" r
  IFS=',' read -ra rs <<< "$roles"
  for r in "${rs[@]}"; do topics="$topics ${ROLE_TOPICS[$r]}"; done
  local from to
  from=$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')
  to=$(date -u +%Y-%m-%dT%H:%M:%S -d "+$VALID_DAYS days")
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- rotamag permissions of '$name', roles: $roles (make_lab_ca.sh; docs/security.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$from</not_before>
        <not_after>$to</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>232</max></id_range>
        </domains>
        <publish>
          <topics>
EOF
    local t
    for t in $(printf '%s\n' $topics | sort -u); do echo "            <topic>$t</topic>"; done
    cat <<EOF
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>*</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$id/permissions.xml"
  smime_sign "$dir" "$id/permissions.xml" "$id/permissions.p7s"
  echo "$roles" > "$id/roles"
}

cmd_enrol() {
  local dir=$1 name=$2 roles=$3
  check_name "$name"
  check_roles "$roles"
  need_ca "$dir"
  local id="$dir/identities/$name"
  mkdir -p "$id"
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem"
  chmod 600 "$id/key.pem"
  quiet openssl req -new -key "$id/key.pem" -subj "/O=$ORG/CN=$name" -out "$id/cert.csr"
  local ext
  ext=$(mktemp)
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$ext"
  quiet openssl x509 -req -in "$id/cert.csr" -CA "$dir/ca/identity_ca.pem" -CAkey "$dir/ca/identity_ca.key" \
    -CAcreateserial -sha256 -days "$VALID_DAYS" -extfile "$ext" -out "$id/cert.pem"
  rm -f "$ext" "$id/cert.csr"
  cmd_grant "$dir" "$name" "$roles"
}

cmd_roles() {
  local r
  for r in $(printf '%s\n' "${!ROLE_TOPICS[@]}" | sort); do
    echo "$r: ${ROLE_TOPICS[$r]:-(nothing beyond the common topics)}"
  done
  echo "every identity: $COMMON_TOPICS"
}

[ $# -ge 1 ] || die "usage: make_lab_ca.sh init|enrol|grant|lab|roles ... (see the header of this script)"
command -v openssl > /dev/null || die "openssl not found (apt-get install openssl)"
case "$1" in
  init)  [ $# -eq 2 ] || die "usage: make_lab_ca.sh init DIR"; cmd_init "$2" ;;
  enrol) [ $# -eq 4 ] || die "usage: make_lab_ca.sh enrol DIR NAME ROLE[,ROLE]"; cmd_enrol "$2" "$3" "$4" ;;
  grant) [ $# -eq 4 ] || die "usage: make_lab_ca.sh grant DIR NAME ROLE[,ROLE]"; cmd_grant "$2" "$3" "$4" ;;
  lab)
    [ $# -eq 2 ] || die "usage: make_lab_ca.sh lab DIR"
    cmd_init "$2"
    for entry in "${LAB_IDENTITIES[@]}"; do cmd_enrol "$2" "${entry%%:*}" "${entry#*:}"; done
    echo "enrolled ${#LAB_IDENTITIES[@]} identities in $2/identities" ;;
  roles) cmd_roles ;;
  *) die "unknown command '$1' (init, enrol, grant, lab, roles)" ;;
esac
