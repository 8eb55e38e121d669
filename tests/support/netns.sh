# shellcheck shell=bash
# Sourced by the tests and tools that run DDS hosts in network namespaces of their own: the hub
# namespace holds a bridge, each host's namespace its end of a veth pair (eth0, SUBNET.N/24) and
# loopback, with multicast off on every link. Nothing is created outside these namespaces, so no
# packet reaches this machine's own network stack; netns_remove deletes them all.
#   netns_usable                      true as root with `ip` and namespaces allowed
#   netns_create ID SUBNET NAME=N...  the hub "$ID-hub" and one namespace "$ID-NAME" per host
#   netns_remove                      every namespace netns_create made
netns_made=()

netns_usable() {
  [ "$(id -u)" = 0 ] && command -v ip >/dev/null || return 1
  local probe="engrais-probe-$$"
  ip netns add "$probe" 2>/dev/null || return 1
  ip netns delete "$probe"
}

netns_create() {
  local id=$1 subnet=$2 hub="$1-hub" spec name n ns
  shift 2
  ip netns add "$hub" || return 1
  netns_made+=("$hub")
  ip -n "$hub" link add br0 type bridge || return 1
  ip -n "$hub" link set br0 multicast off up
  for spec in "$@"; do
    name=${spec%=*}
    n=${spec#*=}
    ns="$id-$name"
    ip netns add "$ns" || return 1
    netns_made+=("$ns")
    ip -n "$hub" link add "p$name" type veth peer name eth0 netns "$ns" || return 1
    ip -n "$hub" link set "p$name" master br0 multicast off up
    ip -n "$ns" addr add "$subnet.$n/24" dev eth0
    ip -n "$ns" link set eth0 multicast off up
    ip -n "$ns" link set lo up
  done
}

netns_remove() {
  local ns
  for ns in "${netns_made[@]}"; do ip netns delete "$ns" 2>/dev/null; done
  netns_made=()
}
