//! A zip archive with stored (uncompressed) entries, which FMI 3.0 allows beside deflate: local
//! headers, the central directory with Unix permissions, and its end record (no zip64: every
//! size and offset below 4 GiB). Every entry carries the zip format's earliest timestamp,
//! 1980-01-01 00:00, so that equal contents give equal archives.

/// One file of an archive.
pub struct Entry<'a> {
    /// Its path in the archive, `/`-separated.
    pub name: &'a str,
    pub contents: &'a [u8],
    /// Unix permission bits (0o644, 0o755).
    pub permissions: u32,
}

/// The archive of `entries`, or `None` when a size or an offset does not fit the format's 32
/// bits or there are more than 65535 entries.
pub fn zip(entries: &[Entry]) -> Option<Vec<u8>> {
    const DOS_DATE_1980_01_01: u16 = (1 << 5) | 1;
    const VERSION: u16 = 20;
    let mut out = Vec::new();
    let mut central = Vec::new();
    for entry in entries {
        let offset = u32::try_from(out.len()).ok()?;
        let size = u32::try_from(entry.contents.len()).ok()?;
        let name_len = u16::try_from(entry.name.len()).ok()?;
        let crc = crc32(entry.contents);
        // Version needed, flags, method (0: stored), time, date, CRC, sizes, name length.
        let common = |buf: &mut Vec<u8>| {
            put16(buf, VERSION);
            put16(buf, 0);
            put16(buf, 0);
            put16(buf, 0);
            put16(buf, DOS_DATE_1980_01_01);
            put32(buf, crc);
            put32(buf, size);
            put32(buf, size);
            put16(buf, name_len);
        };
        put32(&mut out, 0x0403_4b50);
        common(&mut out);
        put16(&mut out, 0); // extra field length
        out.extend_from_slice(entry.name.as_bytes());
        out.extend_from_slice(entry.contents);

        put32(&mut central, 0x0201_4b50);
        put16(&mut central, (3 << 8) | VERSION); // made by Unix, so the permissions count
        common(&mut central);
        put16(&mut central, 0); // extra field length
        put16(&mut central, 0); // comment length
        put16(&mut central, 0); // disk number
        put16(&mut central, 0); // internal attributes
        put32(&mut central, (0o100_000 | entry.permissions) << 16); // regular file, mode
        put32(&mut central, offset);
        central.extend_from_slice(entry.name.as_bytes());
    }
    let count = u16::try_from(entries.len()).ok()?;
    let central_offset = u32::try_from(out.len()).ok()?;
    let central_size = u32::try_from(central.len()).ok()?;
    out.extend_from_slice(&central);
    put32(&mut out, 0x0605_4b50);
    put16(&mut out, 0); // this disk
    put16(&mut out, 0); // the central directory's disk
    put16(&mut out, count);
    put16(&mut out, count);
    put32(&mut out, central_size);
    put32(&mut out, central_offset);
    put16(&mut out, 0); // comment length
    Some(out)
}

fn put16(buf: &mut Vec<u8>, value: u16) {
    buf.extend_from_slice(&value.to_le_bytes());
}

fn put32(buf: &mut Vec<u8>, value: u32) {
    buf.extend_from_slice(&value.to_le_bytes());
}

/// CRC-32 of zip (IEEE 802.3, reflected, polynomial 0xEDB88320), a byte at a time by table.
fn crc32(data: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut table = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut bit = 0;
            while bit < 8 {
                c = if c & 1 == 1 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
                bit += 1;
            }
            table[i] = c;
            i += 1;
        }
        table
    };
    !data.iter().fold(!0u32, |c, &b| {
        TABLE[((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u16_at(b: &[u8], i: usize) -> u16 {
        u16::from_le_bytes([b[i], b[i + 1]])
    }

    fn u32_at(b: &[u8], i: usize) -> u32 {
        u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])
    }

    #[test]
    fn crc32_has_the_standard_check_value() {
        // The check value of CRC-32/ISO-HDLC, the zip CRC, over "123456789".
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    fn the_end_record_points_at_the_central_directory_and_it_at_the_entries() {
        let entries = [
            Entry {
                name: "modelDescription.xml",
                contents: b"<x/>",
                permissions: 0o644,
            },
            Entry {
                name: "binaries/x86_64-linux/m.so",
                contents: &[0, 1, 2, 3, 4, 5],
                permissions: 0o755,
            },
        ];
        let archive = zip(&entries).unwrap();
        let end = archive.len() - 22;
        assert_eq!(u32_at(&archive, end), 0x0605_4b50);
        assert_eq!(u16_at(&archive, end + 10), 2);
        let mut at = u32_at(&archive, end + 16) as usize;
        for entry in &entries {
            assert_eq!(u32_at(&archive, at), 0x0201_4b50);
            assert_eq!(u32_at(&archive, at + 16), crc32(entry.contents));
            assert_eq!(
                u32_at(&archive, at + 38) >> 16,
                0o100_000 | entry.permissions
            );
            let name_len = u16_at(&archive, at + 28) as usize;
            assert_eq!(&archive[at + 46..at + 46 + name_len], entry.name.as_bytes());
            let local = u32_at(&archive, at + 42) as usize;
            assert_eq!(u32_at(&archive, local), 0x0403_4b50);
            let data = local + 30 + name_len;
            assert_eq!(&archive[data..data + entry.contents.len()], entry.contents);
            at += 46 + name_len;
        }
        assert_eq!(at, end);
    }
}
