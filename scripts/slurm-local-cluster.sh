#!/usr/bin/env bash
# A one-node SLURM cluster with accounting on this machine, from Debian's packages, for testing the SLURM
# profile (tests/pipeline/slurm_cluster.sh). No systemd needed: every daemon is started by hand, runs from
# a state directory and is stopped by the pid recorded at its start.
#   scripts/slurm-local-cluster.sh start    install what is missing, write the configs, start mariadb, munged,
#                                          slurmdbd, slurmctld, slurmd, register cluster/account/user
#   scripts/slurm-local-cluster.sh stop     stop exactly the daemons `start` started (by pid), and wait
#   scripts/slurm-local-cluster.sh status   the recorded daemons, and sinfo
#   scripts/slurm-local-cluster.sh env      the environment a client needs (eval "$(... env)")
# Environment: JANSSEN_SLURM_DIR (state directory, default /tmp/janssen-slurm; `start` wipes it),
#   JANSSEN_SLURM_PORT (first of four TCP ports on 127.0.0.1: slurmctld, slurmd, slurmdbd, mariadb;
#   default 46817). The cluster is "janssen", its partition "debug", its account "janssen".
# Clients (sbatch, sinfo, sacct, sacctmgr, Snakemake's --slurm) need SLURM_CONF=$JANSSEN_SLURM_DIR/etc/slurm.conf
# and USER set (Snakemake 7.21 reads it); `env` prints both.
# Set-up facts (Debian 12, slurm 22.05): Snakemake's --slurm checks the account with sacctmgr, hence
# slurmdbd with a local MariaDB; proctrack/linuxproc and task/none avoid cgroups (none in a container).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
S=${JANSSEN_SLURM_DIR:-/tmp/janssen-slurm}
PORT=${JANSSEN_SLURM_PORT:-46817}
CTLD_PORT=$PORT; SLURMD_PORT=$((PORT + 1)); DBD_PORT=$((PORT + 2)); DB_PORT=$((PORT + 3))
CLUSTER=janssen; ACCOUNT=janssen; PARTITION=debug
NODE=$(hostname -s)
USER=${USER:-$(id -un)}; export USER
export SLURM_CONF="$S/etc/slurm.conf"
PIDS="$S/pids"   # one "name pid" line per daemon started, in start order
# Debian puts the daemons in /usr/sbin, which a non-login PATH may lack.
export PATH="$PATH:/usr/sbin:/sbin"

die() { echo "slurm-local-cluster: $*" >&2; exit 1; }
log() { echo "slurm-local-cluster: $*" >&2; }
tail_log() { [ -f "$1" ] && { echo "--- last lines of $1:" >&2; tail -n 25 "$1" >&2; }; return 0; }

# The pid of a recorded daemon, if that process still runs and is the program recorded (no pid reuse).
alive() {  # name pid
  [ -d "/proc/$2" ] || return 1
  local comm; comm=$(cat "/proc/$2/comm" 2>/dev/null) || return 1
  [ "$comm" = "$1" ] || [ "${1:0:15}" = "$comm" ]
}

# Start one daemon in the foreground mode of its program, detached from this shell; record its pid.
#   launch NAME LOGFILE PROGRAM ARGS...   (NAME: the process name the kernel shows, for the pid check)
launch() {
  local name=$1 logfile=$2; shift 2
  # setsid and nice exec the program: $! is the daemon's own pid. nice: the machine is shared, and the
  # jobs slurmd starts inherit its priority.
  setsid nice -n 10 "$@" >> "$logfile" 2>&1 < /dev/null &
  local pid=$!
  echo "$name $pid" >> "$PIDS"
  sleep 0.5
  alive "$name" "$pid" || { tail_log "$logfile"; die "$name (pid $pid) exited at once: $*"; }
}

# Wait (up to $2 seconds) until the command $3... succeeds; else print the log $1 and fail.
wait_for() {
  local logfile=$1 seconds=$2; shift 2
  local deadline=$((SECONDS + seconds))
  while [ $SECONDS -lt $deadline ]; do
    if timeout 10 "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.5
  done
  tail_log "$logfile"
  die "timed out after ${seconds}s waiting for: $*"
}

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

write_configs() {
  mkdir -p "$S"/{etc,log,run,spool/ctld,spool/d,munge,db}
  chmod 700 "$S"
  # This machine as slurmd sees it (CPUs, sockets, cores, threads, memory), under our node name.
  local hw
  hw=$(slurmd -C | head -n1 | sed -e 's/^NodeName=[^ ]* //' -e 's/ UpTime=.*//')
  [ -n "$hw" ] || die "slurmd -C printed no node description"
  # Job ids start from a time-based number so that the SLURM logs Snakemake writes under
  # .snakemake/slurm_logs/ never overwrite those of an earlier test cluster.
  local first_job=$(( ($(date +%s) % 600000) * 100 + 1 ))
  cat > "$S/etc/slurm.conf" <<EOF
# Written by scripts/slurm-local-cluster.sh: a one-node cluster on this machine.
ClusterName=$CLUSTER
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=$USER
SlurmdUser=root
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
AuthInfo=socket=$S/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$S/spool/ctld
SlurmdSpoolDir=$S/spool/d
SlurmctldPidFile=$S/run/slurmctld.pid
SlurmdPidFile=$S/run/slurmd.pid
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups in a container: track processes through /proc, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$DBD_PORT
# The munge socket for talking to slurmdbd (AuthInfo covers the rest).
AccountingStoragePass=$S/munge/munge.socket
AccountingStorageEnforce=associations
JobCompType=jobcomp/none
ReturnToService=2
FirstJobId=$first_job
SchedulerParameters=bf_interval=5
NodeName=$NODE NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=$PARTITION Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  local pass; pass=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
  echo "$pass" > "$S/db/slurm.pass"; chmod 600 "$S/db/slurm.pass"
  cat > "$S/etc/slurmdbd.conf" <<EOF
# Written by scripts/slurm-local-cluster.sh
AuthType=auth/munge
AuthInfo=socket=$S/munge/munge.socket
DbdHost=$NODE
DbdAddr=127.0.0.1
DbdPort=$DBD_PORT
SlurmUser=$USER
LogFile=$S/log/slurmdbd.log
PidFile=$S/run/slurmdbd.pid
DebugLevel=info
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=$pass
StorageLoc=slurm_acct_db
EOF
  # slurmdbd refuses a config that others can read (it holds the database password).
  chown "$USER" "$S/etc/slurmdbd.conf"; chmod 600 "$S/etc/slurmdbd.conf"
  # A fresh munge key for this cluster only.
  dd if=/dev/urandom of="$S/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$S/munge/munge.key"
}

start_mariadb() {
  local D="$S/db/data" sock="$S/db/mysqld.sock"
  mariadb-install-db --no-defaults --datadir="$D" --user="$USER" --auth-root-authentication-method=socket \
    --skip-test-db > "$S/log/mariadb-install.log" 2>&1 || { tail_log "$S/log/mariadb-install.log"; die "mariadb-install-db failed"; }
  launch mariadbd "$S/log/mariadb.log" mariadbd --no-defaults --datadir="$D" --socket="$sock" \
    --bind-address=127.0.0.1 --port="$DB_PORT" --pid-file="$S/run/mariadb.pid" --user="$USER" \
    --skip-name-resolve --innodb-buffer-pool-size=64M --log-error="$S/log/mariadb.log"
  wait_for "$S/log/mariadb.log" 60 mariadb --no-defaults --socket="$sock" -uroot -e "select 1"
  local pass; pass=$(cat "$S/db/slurm.pass")
  mariadb --no-defaults --socket="$sock" -uroot <<EOF || { tail_log "$S/log/mariadb.log"; die "creating the database user failed"; }
CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$pass';
CREATE USER 'slurm'@'localhost' IDENTIFIED BY '$pass';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';
FLUSH PRIVILEGES;
EOF
}

start_munged() {
  launch munged "$S/log/munged.log" munged --foreground --force --socket="$S/munge/munge.socket" \
    --key-file="$S/munge/munge.key" --pid-file="$S/run/munged.pid" --log-file="$S/log/munged.log" \
    --seed-file="$S/munge/munged.seed"
  wait_for "$S/log/munged.log" 20 bash -c "munge -n --socket='$S/munge/munge.socket' | unmunge --socket='$S/munge/munge.socket'"
}

sinfo_state() { sinfo -h -N -n "$NODE" -o %T 2>/dev/null; }
node_idle() { [ "$(sinfo_state)" = idle ]; }

cmd_start() {
  # The munge and MariaDB sockets live in the state directory; a Unix socket path has at most 107 bytes.
  [ ${#S} -le 80 ] || die "state directory path too long for its sockets (${#S} > 80 bytes): $S (set JANSSEN_SLURM_DIR)"
  command -v slurmctld > /dev/null 2>&1 && command -v mariadbd > /dev/null 2>&1 && command -v munged > /dev/null 2>&1 \
    && command -v slurmdbd > /dev/null 2>&1 || "$here/install-deps.sh" slurm
  if [ -f "$PIDS" ]; then
    while read -r name pid; do
      alive "$name" "$pid" && die "a cluster already runs from $S ($name, pid $pid): run '$0 stop' first"
    done < "$PIDS"
  fi
  local p
  for p in "$CTLD_PORT" "$SLURMD_PORT" "$DBD_PORT" "$DB_PORT"; do
    port_free "$p" || die "port $p on 127.0.0.1 is in use (choose others with JANSSEN_SLURM_PORT)"
  done
  rm -rf "$S"
  write_configs
  : > "$PIDS"
  # On any failure from here on, stop what was started.
  trap 'rc=$?; if [ $rc -ne 0 ]; then log "start failed: stopping what was started"; cmd_stop || true; fi' EXIT
  log "mariadb on 127.0.0.1:$DB_PORT"
  start_mariadb
  log "munged"
  start_munged
  log "slurmdbd on 127.0.0.1:$DBD_PORT"
  launch slurmdbd "$S/log/slurmdbd.log" slurmdbd -D
  wait_for "$S/log/slurmdbd.log" 60 sacctmgr -n list cluster
  sacctmgr -i add cluster "$CLUSTER" > /dev/null || { tail_log "$S/log/slurmdbd.log"; die "sacctmgr add cluster failed"; }
  sacctmgr -i add account "$ACCOUNT" Cluster="$CLUSTER" Description="janssen test" Organization=janssen > /dev/null \
    || die "sacctmgr add account failed"
  sacctmgr -i add user "$USER" Account="$ACCOUNT" Cluster="$CLUSTER" > /dev/null || die "sacctmgr add user failed"
  log "slurmctld on 127.0.0.1:$CTLD_PORT"
  launch slurmctld "$S/log/slurmctld.log" slurmctld -D
  wait_for "$S/log/slurmctld.log" 60 scontrol ping
  log "slurmd ($NODE)"
  launch slurmd "$S/log/slurmd.log" slurmd -D -N "$NODE"
  local i
  for ((i = 0; i < 120; i++)); do node_idle && break; sleep 0.5; done
  if ! node_idle; then
    tail_log "$S/log/slurmd.log"; tail_log "$S/log/slurmctld.log"
    sinfo -N -l >&2 || true
    die "node $NODE is not idle after 60 s (state: $(sinfo_state || echo unknown))"
  fi
  trap - EXIT
  log "up: partition $PARTITION, account $ACCOUNT, node $NODE ($(sinfo -h -N -o '%c CPUs, %m MB')); SLURM_CONF=$SLURM_CONF"
}

cmd_stop() {
  [ -f "$PIDS" ] || { log "nothing recorded in $S: nothing to stop"; return 0; }
  # Reverse start order: slurmd, slurmctld, slurmdbd, munged, mariadbd.
  local lines name pid i
  mapfile -t lines < <(tac "$PIDS")
  for line in "${lines[@]}"; do
    read -r name pid <<<"$line"
    alive "$name" "$pid" || continue
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 60; i++)); do alive "$name" "$pid" || break; sleep 0.5; done
    if alive "$name" "$pid"; then
      log "$name (pid $pid) did not stop in 30 s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
      for ((i = 0; i < 20; i++)); do alive "$name" "$pid" || break; sleep 0.5; done
    fi
    alive "$name" "$pid" && log "$name (pid $pid) still runs"
  done
  for line in "${lines[@]}"; do read -r name pid <<<"$line"; alive "$name" "$pid" && return 1; done
  rm -f "$PIDS"
  log "stopped"
}

cmd_status() {
  [ -f "$PIDS" ] || { echo "no cluster recorded in $S"; return 1; }
  local name pid up=0
  while read -r name pid; do
    if alive "$name" "$pid"; then echo "$name pid $pid running"; else echo "$name pid $pid gone"; up=1; fi
  done < "$PIDS"
  sinfo -N -l || up=1
  return $up
}

case "${1:-}" in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  env) printf 'export SLURM_CONF=%q USER=%q\n' "$SLURM_CONF" "$USER" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
