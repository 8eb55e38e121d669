# launch_cfg/robot.yaml with DDS-Security on every host. Fast DDS 2.9 cannot secure a discovery
# server (a secured host given one is refused), so the hosts use simple discovery, announced by
# unicast to every board's address (a list that replaces multicast announcements: a board missing
# from it is found only once it announces itself). Make the files on a machine of the robot with
#   scripts/make-security.sh launch_cfg/robot_secure.yaml /etc/engrais/security
# and give each board only its own HOST.* files with ca.cert.pem and governance.p7s; then on each
#   engrais-host --graph launch_cfg/robot_secure.yaml --host <rasp1|rasp2|rasp3|rasp4|central|pc>
extends: robot.yaml

graph:
  discovery_server: ""
  discovery_peers: [192.168.10.101, 192.168.10.102, 192.168.10.103, 192.168.10.104,
                    192.168.10.105, 192.168.10.110]

security: {directory: /etc/engrais/security}
