# shellcheck shell=bash
# Installing the Debian packages a script needs, once for every script of the project.
# Sourced (not run) by tools/run.sh and tools/vcan/guest-image.sh:
#   install_debian_packages [APT-GET INSTALL OPTION...] PACKAGE...
#       installs those of the packages that are missing (apt-get install -y -qq, with sudo when
#       not root), after an apt-get update (at most once per shell); says "installing: ..." on
#       stdout first, prefixed with $package_log_prefix (empty unless the caller sets it).
#       Options are the leading words that start with "-", e.g. --no-install-recommends.
#   apt_update_once
#       apt-get update -qq, unless this shell has done it already. A $(...) subshell's update is
#       not remembered by its parent.
# Both print apt-get's own messages on stdout: a caller whose stdout carries its results
# redirects the call (>&2).

package_log_prefix=${package_log_prefix:-}
package_sudo=()
[[ $(id -u) -eq 0 ]] || package_sudo=(sudo)
package_apt_updated=0

apt_update_once() {
  ((package_apt_updated)) && return 0
  "${package_sudo[@]}" apt-get update -qq
  package_apt_updated=1
}

install_debian_packages() {
  local options=() missing=() installed p
  while (($#)) && [[ $1 == -* ]]; do options+=("$1"); shift; done
  (($#)) || return 0
  # One dpkg-query for all of them (callers run this every time).
  installed=$(dpkg-query -W -f='${Package} ${Status}\n' "$@" 2>/dev/null || true)
  for p in "$@"; do
    grep -qx "$p install ok installed" <<<"$installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  echo "${package_log_prefix}installing: ${missing[*]}"
  apt_update_once
  DEBIAN_FRONTEND=noninteractive "${package_sudo[@]}" apt-get install -y -qq "${options[@]}" \
    "${missing[@]}" >/dev/null
}
