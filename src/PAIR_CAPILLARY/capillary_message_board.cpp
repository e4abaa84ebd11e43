/* ----------------------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.
   Bridge engine, the message board -- see capillary_message_board.h
------------------------------------------------------------------------- */

#include "capillary_message_board.h"

using namespace LAMMPS_NS;

/* ----------------------------------------------------------------------
   the message board
------------------------------------------------------------------------- */

void MessageBoard::reset(int nall)
{
  for (int a : touched)
    if (a < (int) head.size()) head[a] = -1;
  touched.clear();
  if ((int) head.size() < nall) head.resize(nall, -1);
  msgs.clear();
  link.clear();
  sent.clear();
}

void MessageBoard::post(int a, int kind, tagint jtag, double v, double s)
{
  if (head[a] < 0) touched.push_back(a);
  msgs.push_back({a, kind, jtag, v, s});
  link.push_back(head[a]);
  sent.push_back(0);
  head[a] = (int) msgs.size() - 1;
}

bigint MessageBoard::pending(int nlocal) const
{
  bigint n = 0;
  for (int a : touched)
    if (a >= nlocal)
      for (int k = head[a]; k >= 0; k = link[k]) n += !sent[k];
  return n;
}

// per swap: the number of messages, then per message (offset in the swap * 8 + kind,
// partner, volume, share); what does not fit in SLOT doubles per atom of the swap stays
// for the next comm
int MessageBoard::pack(int n, int first, double *buf)
{
  if (n == 0) return 0;    // the receiver expects nothing (comm_style tiled sends n)
  const int cap = SLOT * n;
  int m = 1, count = 0;
  for (int a : touched) {
    if (a < first || a >= first + n) continue;
    for (int k = head[a]; k >= 0; k = link[k]) {
      if (sent[k]) continue;
      if (m + 4 > cap) break;
      const Message &msg = msgs[k];
      buf[m++] = (double) KINDS * (a - first) + msg.kind;
      buf[m++] = ubuf(msg.partner).d;
      buf[m++] = msg.v;
      buf[m++] = msg.share;
      sent[k] = 1;
      count++;
    }
  }
  buf[0] = count;
  return m;
}

void MessageBoard::unpack(int n, const int *list, const double *buf)
{
  // no atom in this swap, no message: buf may hold an older swap's data (brick skips
  // the exchange of a swap without atoms)
  if (n == 0) return;
  const int count = static_cast<int>(buf[0]);
  for (int c = 0, m = 1; c < count; c++, m += 4) {
    const long code = static_cast<long>(buf[m]);
    post(list[code / KINDS], (int) (code % KINDS), (tagint) ubuf(buf[m + 1]).i, buf[m + 2],
         buf[m + 3]);
  }
}

