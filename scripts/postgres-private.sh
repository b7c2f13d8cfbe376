#!/usr/bin/env bash
# A private PostgreSQL server for tests, benchmarks and trying slamtune out: its own data folder,
# listening on 127.0.0.1 only, trust authentication for the user 'slamtune' (loopback only, so
# nobody off this machine can reach it), stopped with 'down'.
#   scripts/postgres-private.sh up DIR [PORT]   prints the storage URL on stdout
#   scripts/postgres-private.sh down DIR
#   scripts/postgres-private.sh restart DIR     stop and start on the same port (fault tests)
#   scripts/postgres-private.sh crash DIR       the same with an immediate stop: what the
#                                               server had not written out is lost, as in a
#                                               power cut of the server process (fault tests)
# PostgreSQL refuses to run as root: as root the server runs as the 'postgres' user (from
# Debian's postgresql package), or 'nobody' when that user does not exist.
set -euo pipefail

usage() {
  echo "usage: $0 up DIR [PORT] | down DIR | restart DIR | crash DIR" >&2
  exit 2
}
[ $# -ge 2 ] || usage
action=$1
dir=$(realpath -m "$2")
port_arg=${3:-}

bin=""
for candidate in /usr/lib/postgresql/*/bin; do
  [ -x "$candidate/initdb" ] && bin=$candidate
done
if [ -z "$bin" ]; then
  echo "postgres-private: no PostgreSQL server found under /usr/lib/postgresql (install the" \
    "'postgresql' package: scripts/install-deps.sh does)" >&2
  exit 1
fi

as_owner=()
if [ "$(id -u)" -eq 0 ]; then
  owner=postgres
  id "$owner" >/dev/null 2>&1 || owner=nobody
  as_owner=(runuser -u "$owner" --)
fi

pg_ctl() { "${as_owner[@]}" "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 "$@" >/dev/null; }

start() {
  local port=$1
  pg_ctl -o "-p $port -k $dir -c listen_addresses=127.0.0.1" start
}

case "$action" in
  up)
    mkdir -p "$dir"
    if [ ! -d "$dir/data" ]; then
      [ ${#as_owner[@]} -gt 0 ] && chown "$owner" "$dir"
      if [ ${#as_owner[@]} -gt 0 ] && ! runuser -u "$owner" -- test -x "$dir"; then
        echo "postgres-private: the '$owner' user cannot enter $dir (a parent folder is" \
          "private); use a folder it can reach, e.g. under /tmp" >&2
        exit 1
      fi
      "${as_owner[@]}" "$bin/initdb" -D "$dir/data" -U slamtune --auth=trust -E UTF8 \
        --locale=C.UTF-8 >"$dir/initdb.log" 2>&1 || {
        echo "postgres-private: initdb failed, see $dir/initdb.log:" >&2
        tail -5 "$dir/initdb.log" >&2
        exit 1
      }
      cat >>"$dir/data/postgresql.conf" <<'EOF'
max_connections = 300
shared_buffers = 256MB
EOF
    fi
    # Already running (an earlier 'up' without 'down'): the same server, the same URL.
    if [ -f "$dir/port" ] && "${as_owner[@]}" "$bin/pg_ctl" -D "$dir/data" status >/dev/null 2>&1; then
      echo "postgresql://slamtune@127.0.0.1:$(cat "$dir/port")/slamtune"
      exit 0
    fi
    started=""
    for _ in 1 2 3 4 5 6 7 8; do
      port=${port_arg:-$((20000 + RANDOM % 20000))}
      if start "$port" 2>>"$dir/start.err"; then
        started=$port
        break
      fi
      [ -n "$port_arg" ] && break
    done
    if [ -z "$started" ]; then
      echo "postgres-private: the server did not start, see $dir/server.log:" >&2
      tail -5 "$dir/server.log" >&2 || true
      exit 1
    fi
    echo "$started" >"$dir/port"
    "${as_owner[@]}" "$bin/psql" -h 127.0.0.1 -p "$started" -U slamtune -d postgres -qAt \
      -c "SELECT 1 FROM pg_database WHERE datname='slamtune'" | grep -q 1 ||
      "${as_owner[@]}" "$bin/createdb" -h 127.0.0.1 -p "$started" -U slamtune slamtune
    echo "postgresql://slamtune@127.0.0.1:$started/slamtune"
    ;;
  down)
    [ -d "$dir/data" ] || exit 0
    pg_ctl -m fast stop 2>/dev/null || true
    ;;
  restart | crash)
    [ -f "$dir/port" ] || { echo "postgres-private: $dir has no server (run 'up' first)" >&2; exit 1; }
    if [ "$action" = crash ]; then pg_ctl -m immediate stop; else pg_ctl -m fast stop; fi
    start "$(cat "$dir/port")"
    ;;
  *) usage ;;
esac
